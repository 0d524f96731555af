# $(call lwir_stage,NAME,UPSTREAM STAGES,ARTIFACT FILE[,shards]): the rules of one pipeline stage.
#   <stamps>/NAME.slice  the stage's canonical config slice, rewritten only when it changes
#   <artifacts>/FILE     made by build/bin/lwir-NAME from the slice, the binary and the upstream
#   NAME                 phony target: that artifact and everything it needs
# A stage marked `shards` (it checks and merges its own --shard I/N parts) runs with
# SCHEDULER=slurm as a Slurm job array merged here (pipelines/slurm_array.sh, docs/cluster.md);
# every other stage, and every stage with SCHEDULER=local (the default), runs on this host.
LWIR_STAGE_NAMES :=
SCHEDULER ?= local
ifeq ($(filter local slurm,$(SCHEDULER)),)
$(error SCHEDULER=$(SCHEDULER): must be local or slurm)
endif
export SHARDS TASK_CPUS TASK_MEM_MB TASK_TIME_MIN SLURM_ARGS TASK_LAUNCHER

# $(call lwir_stage_command,NAME,shards or empty): how the stage's artifact is made.
lwir_stage_command = $(if $(and $(filter slurm,$(SCHEDULER)),$(2)),\
  bash pipelines/slurm_array.sh $(1) $(CONFIG) $(ARTIFACTS) $(BIN),\
  $(BIN)/lwir-$(1) --config $(CONFIG) --artifacts $(ARTIFACTS))

define lwir_stage
LWIR_STAGE_NAMES += $(1)
$(1)_UPSTREAM := $(2)
$(1)_ARTIFACT := $(ARTIFACTS)/$(3)

$(STAMPS)/$(1).slice: $(BIN)/lwir-$(1) FORCE
	@mkdir -p $$(@D)
	@new=$$@.new.$$$$$$$$; $(BIN)/lwir-$(1) --config $(CONFIG) --print-slice > $$$$new || \
	  { rm -f $$$$new; exit 1; }; \
	if cmp -s $$$$new $$@; then rm -f $$$$new; \
	  else mv $$$$new $$@; echo "[make] $(1): config slice changed"; fi

$$($(1)_ARTIFACT): $(STAMPS)/$(1).slice $(BIN)/lwir-$(1) $(foreach upstream,$(2),$$($(upstream)_ARTIFACT))
	@LWIR_CONFIG_NAME=$(CONFIG) bash pipelines/run_stage.sh $(ARTIFACTS) $(1) $$@ $$^ -- \
	  $(call lwir_stage_command,$(1),$(4))

.PHONY: $(1)
$(1): $$($(1)_ARTIFACT)
endef
