# User-facing targets over the main pipeline's stages (pipelines/main.mk, from the registry).
LWIR_ALL_ARTIFACTS := $(foreach stage,$(LWIR_STAGE_NAMES),$($(stage)_ARTIFACT))

.PHONY: all test bench status clean stages help kaist-eval report

all: $(LWIR_ALL_ARTIFACTS)
	@echo "[make] $(RUN_NAME): all stages up to date in $(ARTIFACTS)"

test: build test-deps
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 1200

# Benchmarks (bench/): each prints its timings as ratios against a baseline of the same run.
bench: build
	@for benchmark in $(BUILD_DIR)/bench/lwir-bench-*; do echo "== $$benchmark"; "$$benchmark"; done

# Not part of `all`: the KAIST / Caltech LAMR of the detectors named in the config's kaist_eval
# section (by default the three published detectors on ../shared/kaist-eval).
kaist-eval: build
	@$(BIN)/lwir-kaist-eval --config $(CONFIG) --artifacts $(ARTIFACTS)

# The run's HTML report (artifacts/<run>/report/index.html) after bringing the pipeline up to date;
# the studies appear in it when they were run.
report: all
	@$(BIN)/lwir-report --config $(CONFIG) --artifacts $(ARTIFACTS)

# Like `dvc status`: which stages would run, and why (the keys that changed; VERBOSE=1: the
# whole slices too). Touches nothing.
status: build
	@LWIR_STATUS_VERBOSE=$(VERBOSE) bash pipelines/status.sh "$(CONFIG)" "$(ARTIFACTS)" "$(BIN)" \
	  $(foreach stage,$(LWIR_STAGE_NAMES),"$(stage):$($(stage)_ARTIFACT):$(strip $($(stage)_UPSTREAM))")

# One line per stage: name, artifact, upstream stages (read by tests/pipeline).
stages:
	@$(foreach stage,$(LWIR_STAGE_NAMES),echo "$(stage) $($(stage)_ARTIFACT) $(strip $($(stage)_UPSTREAM))";)

clean:
	rm -rf -- "$(ARTIFACTS)"

help:
	@sed -n '2,12p' Makefile.pipeline
