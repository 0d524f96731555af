# Studies over the stages (docs/studies.md); none is part of `all`.

# Misalignment tolerance of the run's camera (paper Fig. 9, 10): one F per perturbation.
study-misalignment: $(fzp-mask_ARTIFACT) $(kirchhoff-sim_ARTIFACT) $(bfgs-fit_ARTIFACT)
	@$(BIN)/lwir-misalignment --config $(CONFIG) --artifacts $(ARTIFACTS)

# MTF against angle of several mask designs (paper Fig. 7). The study config
# configs/studies/$(MTF_STUDY).json lists one run config per design (mtf_compare.runs); each run's
# pipeline up to its `mtf` stage is brought up to date in artifacts/<run>/ by the same DAG rules
# (so a rerun recomputes only what a changed config needs), then the designs are compared in
# artifacts/$(MTF_STUDY)/. MTF_STUDY=paper-mtf is the paper-scale study (hours per design).
MTF_STUDY ?= mtf
MTF_STUDY_CONFIG := configs/studies/$(MTF_STUDY).json
# The runs: the quoted *.json paths of the study config that exist (mtf_compare.runs; a run that
# does not exist is reported by lwir-mtf-compare, which reads the list itself).
MTF_STUDY_RUNS = $(wildcard $(shell grep -o '"[^"]*\.json"' $(MTF_STUDY_CONFIG) | tr -d '"'))

study-mtf: build
	@test -f $(MTF_STUDY_CONFIG) || { echo "study-mtf: no $(MTF_STUDY_CONFIG)" >&2; exit 2; }
	@for run in $(MTF_STUDY_RUNS); do \
	  $(MAKE) -f Makefile.pipeline CONFIG=$$run ARTIFACTS=artifacts/$$(basename $$run .json) mtf; \
	done
	@$(BIN)/lwir-mtf-compare --config $(MTF_STUDY_CONFIG) --artifacts artifacts/$(MTF_STUDY)

.PHONY: study-misalignment study-mtf
