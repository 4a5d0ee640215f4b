# HybridVR::RenderingReference: the CPU reference integrator (ground truth for the mappers).
# No GPU code: double precision, parallel over pixels with vtkSMPTools.
set(classes
  vtkHybridReferenceIntegrator)

# Plain C++ helpers (not vtkObjects, not wrapped, not installed).
set(private_headers
  vtkHybridReferenceRayKernel.h
  vtkHybridReferenceTransferFunctions.h)

set(sources
  vtkHybridReferenceTransferFunctions.cxx)

vtk_module_add_module(HybridVR::RenderingReference
  CLASSES         ${classes}
  SOURCES         ${sources}
  PRIVATE_HEADERS ${private_headers})
