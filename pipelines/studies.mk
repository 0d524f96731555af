# Studies over the stages (docs/studies.md); none is part of `all`.

# $(call lwir_study_output,STUDY): the study's own folder: ARTIFACTS when given (command line or
# environment), else artifacts/STUDY.
lwir_study_output = $(if $(filter command line environment,$(origin ARTIFACTS)),$(ARTIFACTS),artifacts/$(1))
# $(call lwir_study,KIND,STUDY_CONFIG,OUTPUT): pipelines/study.sh brings the study's runs up to
# date (each in its `artifacts_root`/<run>/) and runs the study stage. It reads the study's
# keys through the stage binary and refuses an unsafe path naming its key (`check-path` below),
# so no value of a JSON file reaches a recipe's text.
lwir_study = bash $(LWIR_HOME)/pipelines/study.sh $(1) "$(MAKE)" "$(LWIR_HOME)" "$(BIN)" "$(2)" "$(3)" $(4)

# Misalignment tolerance of the run's camera (paper Fig. 9, 10): one F per perturbation.
# With SCHEDULER=slurm the perturbed cameras' columns are a job array (docs/cluster.md).
study-misalignment: $(fzp-mask_ARTIFACT) $(kirchhoff-sim_ARTIFACT) $(bfgs-fit_ARTIFACT)
	@$(if $(filter slurm,$(SCHEDULER)),bash $(LWIR_HOME)/pipelines/slurm_array.sh misalignment $(CONFIG) $(ARTIFACTS) $(BIN),\
	  $(BIN)/lwir-misalignment --config $(CONFIG) --artifacts $(ARTIFACTS))

# MTF against angle of several mask designs (paper Fig. 7). The study config
# configs/studies/$(MTF_STUDY).json lists one run config per design (mtf_compare.runs); each run's
# pipeline up to its `mtf` stage is brought up to date in artifacts/<run>/ by the same DAG rules
# (so a rerun recomputes only what a changed config needs), then the designs are compared in
# artifacts/$(MTF_STUDY)/. MTF_STUDY=paper-mtf is the paper-scale study (hours per design).
MTF_STUDY ?= mtf
MTF_STUDY_CONFIG := configs/studies/$(MTF_STUDY).json
# A study config with `mtf_compare.mtf` measures every run itself (one set of angles and
# decoders for all cameras): each run is brought up to its U* fit, a lens or pinhole camera
# (ura.family "single") up to its mask only; a run that extends another starts from its F
# (pipelines/seed_run.sh). The stage binaries answer from each config's resolved `extends` chain.
study-mtf: build
	@test -f $(MTF_STUDY_CONFIG) || { echo "study-mtf: no $(MTF_STUDY_CONFIG)" >&2; exit 2; }
	@+$(call lwir_study,mtf,$(MTF_STUDY_CONFIG),$(call lwir_study_output,$(MTF_STUDY)))

# Paper Fig. 7 with practical decoders (issue 26): the tuned and untuned paper cameras (U* and F*
# from each whole F, 2-2.5 h each), the 37 x 37 MURA at 2 mm and the Fresnel-lens camera (direct,
# from columns), measured by mtf-compare with configs/studies/paper-fig7.json's mtf_compare.mtf.
study-fig7:
	@$(MAKE) -f $(LWIR_HOME)/Makefile.pipeline study-mtf MTF_STUDY=paper-fig7

# The same under one absolute noise sigma for every camera (issue 35): each run extends its
# study-fig7 run, whose F (or lens columns) it starts from; only mu, F* and U* are refitted.
study-fig7-absolute:
	@$(MAKE) -f $(LWIR_HOME)/Makefile.pipeline study-mtf MTF_STUDY=paper-fig7-absolute

# The same under the sensor's own noise (issue 36: noise.model netd, one datasheet NETD for every
# camera, through each camera's radiometry); F and lens columns reused as above.
study-fig7-netd:
	@$(MAKE) -f $(LWIR_HOME)/Makefile.pipeline study-mtf MTF_STUDY=paper-fig7-netd

# Chrome against etched silicon with practical decoders (issue 36): the tuned 3-zone paper camera
# and the same mask etched in silicon (its own whole F, 2-3 h), U* and F* each; then the same
# under the sensor's noise, both F reused.
study-fig7-phase:
	@$(MAKE) -f $(LWIR_HOME)/Makefile.pipeline study-mtf MTF_STUDY=paper-fig7-phase

study-fig7-phase-netd:
	@$(MAKE) -f $(LWIR_HOME)/Makefile.pipeline study-mtf MTF_STUDY=paper-fig7-phase-netd

.PHONY: study-misalignment study-mtf study-fig7 study-fig7-absolute study-fig7-netd
.PHONY: study-fig7-phase study-fig7-phase-netd

# Mask designs compared from columns of F on demand (docs/studies.md), at any scale: the study
# config configs/studies/$(DESIGN_STUDY).json lists one run per design (design_study.runs); each is
# brought up to its mask (fzp-mask) by the same DAG, or up to its U* fit when the study validates
# against the whole F (compare_full_f), then lwir-design-study computes only the columns it needs
# through each run's column cache. CONFIG=configs/paper.json picks the paper-scale study. With
# SCHEDULER=slurm the columns are a job array and the scores are computed here (docs/cluster.md).
DESIGN_STUDY ?= $(if $(filter paper,$(RUN_NAME)),paper-design,design)
DESIGN_STUDY_CONFIG := configs/studies/$(DESIGN_STUDY).json

study-design: build
	@test -f $(DESIGN_STUDY_CONFIG) || { echo "study-design: no $(DESIGN_STUDY_CONFIG)" >&2; exit 2; }
	@+$(call lwir_study,design,$(DESIGN_STUDY_CONFIG),$(call lwir_study_output,$(DESIGN_STUDY)),$(SCHEDULER))

# `check-path` (pipelines/study.sh): the refusal of make's own paths, for a value read from a
# study config; LWIR_CHECK_WHAT names it. Read by $(value ...): as given, since make would expand
# a "$(...)" in it as a variable reference.
ifneq ($(filter check-path,$(MAKECMDGOALS)),)
$(if $(strip $(value LWIR_CHECK_VALUE)),,$(error $(value LWIR_CHECK_WHAT) is empty: give a path))
$(call lwir_check_path,$(value LWIR_CHECK_WHAT),$(value LWIR_CHECK_VALUE))
endif
check-path: ; @:

.PHONY: check-path
.PHONY: study-design
