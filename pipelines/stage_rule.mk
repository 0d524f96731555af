# $(call lwir_stage,NAME,UPSTREAM STAGES,ARTIFACT FILE): the rules of one pipeline stage.
#   <stamps>/NAME.slice  the stage's canonical config slice, rewritten only when it changes
#   <artifacts>/FILE     made by build/bin/lwir-NAME from the slice, the binary and the upstream
#   NAME                 phony target: that artifact and everything it needs
LWIR_STAGE_NAMES :=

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
	  $(BIN)/lwir-$(1) --config $(CONFIG) --artifacts $(ARTIFACTS)

.PHONY: $(1)
$(1): $$($(1)_ARTIFACT)
endef
