# The main pipeline (paper sections 3-4; docs/pipeline.md). Its stages, their inputs and their
# artifacts are declared once, in common/pipeline/stage_registry.cpp; any stage binary prints
# them as make rules (`lwir-ura --print-dag`) into $(BUILD_DIR)/pipeline_dag.mk, which is remade
# after every build and included here (make restarts once when it changes). Goals that need no
# stage rules do not build it.
LWIR_DAG := $(BUILD_DIR)/pipeline_dag.mk
LWIR_GOALS_WITHOUT_DAG := help clean deps test-deps build
ifneq ($(filter-out $(LWIR_GOALS_WITHOUT_DAG),$(or $(MAKECMDGOALS),all)),)
include $(LWIR_DAG)
endif

$(LWIR_DAG): build
	@new=$@.new.$$$$; $(BIN)/lwir-ura --print-dag > $$new || { rm -f $$new; exit 1; }; \
	if cmp -s $$new $@; then rm -f $$new; else mv $$new $@; fi
