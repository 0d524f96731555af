# User-facing targets over the main pipeline's stages (pipelines/main.mk, from the registry).
LWIR_ALL_ARTIFACTS := $(foreach stage,$(LWIR_STAGE_NAMES),$($(stage)_ARTIFACT))

.PHONY: all test bench status dag clean stages help kaist-eval lens-mtf calibrate calibrate-captures report

all: $(LWIR_ALL_ARTIFACTS)
	@echo "[make] $(RUN_NAME): all stages up to date in $(ARTIFACTS)"

test: build-all test-deps
	@$(if $(LWIR_INSTALLED_BIN),echo "make test: run it in the source tree (an installed prefix holds no tests)" >&2; exit 2)
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 1200

# Benchmarks (bench/): each prints its timings as ratios against a baseline of the same run.
bench: build-all
	@for benchmark in $(BUILD_DIR)/bench/lwir-bench-*; do echo "== $$benchmark"; "$$benchmark"; done

# Not part of `all`: the KAIST / Caltech LAMR of the detectors named in the config's kaist_eval
# section (by default the three published detectors on ../shared/kaist-eval).
kaist-eval: build
	@$(BIN)/lwir-kaist-eval --config $(CONFIG) --artifacts $(ARTIFACTS)

# Not part of `all`: the MTF of a lens or pinhole camera (ura.family "single") from the columns of
# F it needs, without the whole F (docs/studies.md, "The Fresnel-lens camera").
lens-mtf: $(fzp-mask_ARTIFACT)
	@$(BIN)/lwir-lens-mtf --config $(CONFIG) --artifacts $(ARTIFACTS)

# Not part of `all`: the camera as assembled, fitted to captured point-source frames in
# CAPTURES=DIR (docs/calibration.md); it writes <run>-as-built-<unit>.json beside the run's artifacts.
# calibrate-captures CAPTURES=DIR writes synthetic captures of the camera perturbed by
# calibrate.synthetic into the new folder DIR.
# Without CAPTURES, the config's calibrate.captures (the stage names both when neither is given).
calibrate: $(fzp-mask_ARTIFACT)
	@$(BIN)/lwir-calibrate --config $(CONFIG) --artifacts $(ARTIFACTS) $(if $(CAPTURES),--captures $(CAPTURES))

calibrate-captures: $(fzp-mask_ARTIFACT)
	@test -n "$(CAPTURES)" || { echo "calibrate-captures: name the new folder: CAPTURES=DIR" >&2; exit 2; }
	@$(BIN)/lwir-calibrate --config $(CONFIG) --artifacts $(ARTIFACTS) --make-captures $(CAPTURES)

# The run's HTML report (artifacts/<run>/report/index.html) after bringing the pipeline up to date;
# the studies appear in it when they were run.
report: all
	@$(call lwir_draw_dag)
	@$(BIN)/lwir-report --config $(CONFIG) --artifacts $(ARTIFACTS)

# Like `dvc status`: which stages would run, and why (the keys that changed; VERBOSE=1: the
# whole slices too). Touches nothing.
LWIR_STATUS_ARGUMENTS = "$(CONFIG)" "$(ARTIFACTS)" "$(BIN)" \
  $(foreach stage,$(LWIR_STAGE_NAMES),"$(stage):$($(stage)_ARTIFACT):$(strip $($(stage)_UPSTREAM))")
status: build
	@LWIR_STATUS_VERBOSE=$(VERBOSE) bash $(LWIR_HOME)/pipelines/status.sh $(LWIR_STATUS_ARGUMENTS)

# Like `dvc dag`: the run's DAG drawn by Graphviz, each stage coloured by its state as `status`
# gives it: <artifacts>/dag/dag.svg and dag.png (the report shows it). Touches nothing else.
lwir_draw_dag = bash $(LWIR_HOME)/pipelines/dag.sh "$(ARTIFACTS)/dag" $(LWIR_STATUS_ARGUMENTS)
dag: build
	@$(call lwir_draw_dag)

# One line per stage: name, artifact, upstream stages (read by tests/pipeline).
stages:
	@$(foreach stage,$(LWIR_STAGE_NAMES),echo "$(stage) $($(stage)_ARTIFACT) $(strip $($(stage)_UPSTREAM))";)

# Deletes the run directory only (pipelines/clean_run.sh: refuses a folder that is not one run's).
clean: export LWIR_CLEAN_DIR := $(ARTIFACTS)
clean: export LWIR_CLEAN_RUN := $(RUN_NAME)
clean:
	@bash $(LWIR_HOME)/pipelines/clean_run.sh

help:
	@sed -n '2,12p' $(LWIR_HOME)/Makefile.pipeline
