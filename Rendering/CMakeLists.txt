set(classes
  vtkParallelRayCastMapper)

# The ray caster in plain C++ (tested without a window): ray geometry, scan conversion,
# sampling, the fast and the reference integrators.
set(raycaster_classes
  vtkPARCRayGeometry
  vtkPARCScanConversion
  vtkPARCCellMask
  vtkPARCSampling
  vtkPARCBrickSampling
  vtkPARCFastIntegrator
  vtkPARCChunkPasses
  vtkPARCPreIntegration
  vtkPARCReferenceIntegrator)
# Header-only: the cube walk and the pre-integrated ray (inlined into the fast integrator's
# loop), the baseline/AVX2 dispatch of hot loops, and the umbrella header of the pieces above.
set(raycaster_headers
  vtkPARCCubeWalk.h
  vtkPARCInstructionSets.h
  vtkPARCPreIntegratedRay.h
  vtkPARCRayCaster.h)

# Sort-last compositing in plain C++: one dispatch, one file per schedule.
set(compositing_classes
  vtkPARCCompositor
  vtkPARCCompositeImage
  vtkPARCBinarySwap
  vtkPARCDirectSend
  vtkPARCPipelineCompositing)
# Header-only: every message tag of the project.
set(compositing_headers
  vtkPARCCompositeTags.h)

# The mapper's own concerns, each in one file.
set(mapper_classes
  vtkPARCSampleWindow
  vtkPARCControllerTransport
  vtkPARCFrameProtocol
  vtkPARCPieceMove
  vtkPARCRankStatistics
  vtkPARCRayCastImage
  vtkPARCSceneBridge
  vtkPARCViewCost)

vtk_module_add_module(PARC::Rendering
  CLASSES ${classes}
  NOWRAP_CLASSES ${raycaster_classes} ${compositing_classes} ${mapper_classes}
  NOWRAP_HEADERS ${raycaster_headers} ${compositing_headers})
vtk_module_compile_features(PARC::Rendering PUBLIC cxx_std_14)

# The rays' square roots only ever see sums of squares: without errno they vectorise (the
# results are the same bits).
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(vtkPARCRayGeometry.cxx PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
endif ()

# The fast integrator's gathering pass, in Highway's AVX2 target. Not contracted: Highway's
# AVX2 target enables FMA, and a fused multiply-add would round once where the scalar passes
# round twice (the two copies must give the same bits).
if (hwy_FOUND)
  set_source_files_properties(vtkPARCChunkPasses.cxx PROPERTIES
    COMPILE_DEFINITIONS VTKPARC_HAVE_HIGHWAY=1 COMPILE_OPTIONS "-ffp-contract=off")
  vtk_module_link(PARC::Rendering PRIVATE hwy::hwy)
endif ()
