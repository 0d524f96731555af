# The main pipeline, upstream first (paper sections 3-4; docs/pipeline.md).
$(eval $(call lwir_stage,ura,,ura.h5))
$(eval $(call lwir_stage,fzp-mask,ura,mask.h5))
$(eval $(call lwir_stage,kirchhoff-sim,fzp-mask,F.h5))
$(eval $(call lwir_stage,tikhonov,kirchhoff-sim,Fstar.h5))
$(eval $(call lwir_stage,bfgs-fit,tikhonov ura kirchhoff-sim,ustar.h5))
$(eval $(call lwir_stage,sensor-sim,kirchhoff-sim,sensor.h5))
$(eval $(call lwir_stage,reconstruct,bfgs-fit ura tikhonov sensor-sim,reconstruct.h5))
