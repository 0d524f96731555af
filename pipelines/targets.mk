# User-facing targets over the stages declared in pipelines/main.mk.
LWIR_ALL_ARTIFACTS := $(foreach stage,$(LWIR_STAGE_NAMES),$($(stage)_ARTIFACT))

.PHONY: all test bench status clean stages help kaist-eval study-misalignment

all: $(LWIR_ALL_ARTIFACTS)
	@echo "[make] $(RUN_NAME): all stages up to date in $(ARTIFACTS)"

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 1200

# Benchmarks (bench/): each prints its timings as ratios against a baseline of the same run.
bench: build
	@for benchmark in $(BUILD_DIR)/bench/lwir-bench-*; do echo "== $$benchmark"; "$$benchmark"; done

# Not part of `all`: the KAIST / Caltech LAMR of the detectors named in the config's kaist_eval
# section (by default the three published detectors on ../shared/kaist-eval).
kaist-eval: build
	@$(BIN)/lwir-kaist-eval --config $(CONFIG) --artifacts $(ARTIFACTS)

# Not part of `all`: misalignment tolerance of the run's camera (one F per perturbation).
study-misalignment: $(fzp-mask_ARTIFACT) $(kirchhoff-sim_ARTIFACT) $(bfgs-fit_ARTIFACT)
	@$(BIN)/lwir-misalignment --config $(CONFIG) --artifacts $(ARTIFACTS)

# Like `dvc status`: which stages would run, and why. Touches nothing.
status: build
	@bash pipelines/status.sh "$(CONFIG)" "$(ARTIFACTS)" "$(BIN)" \
	  $(foreach stage,$(LWIR_STAGE_NAMES),"$(stage):$($(stage)_ARTIFACT):$(strip $($(stage)_UPSTREAM))")

# One line per stage: name, artifact, upstream stages (read by tests/pipeline).
stages:
	@$(foreach stage,$(LWIR_STAGE_NAMES),echo "$(stage) $($(stage)_ARTIFACT) $(strip $($(stage)_UPSTREAM))";)

clean:
	rm -rf -- "$(ARTIFACTS)"

help:
	@sed -n '2,12p' Makefile.pipeline
