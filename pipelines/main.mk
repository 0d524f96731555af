# The main pipeline (paper sections 3-4; docs/pipeline.md). Its stages, their inputs and their
# artifacts are declared once, in common/pipeline/stage_registry.cpp; any stage binary prints
# them as make rules (`lwir-ura --print-dag`) into $(BUILD_DIR)/pipeline_dag.mk, which is remade
# after every build that relinked and included here (make restarts once when it changes). Goals that need no
# stage rules do not build it.
LWIR_DAG := $(or $(LWIR_INSTALLED_DAG),$(BUILD_DIR)/pipeline_dag.mk)
LWIR_GOALS_WITHOUT_DAG := help clean deps test-deps build build-all check-path
ifneq ($(filter-out $(LWIR_GOALS_WITHOUT_DAG),$(or $(MAKECMDGOALS),all)),)
include $(LWIR_DAG)
endif

# Written by the build when it relinks (pipelines/setup.mk); made here only when missing, so that
# a make with nothing to build starts no stage binary for it.
$(LWIR_DAG): | build
	@$(call lwir_write_dag)
