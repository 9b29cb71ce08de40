// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCVolumeRepresentation.h"

#include "vtkAlgorithmOutput.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMetaReader.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVLODVolume.h"
#include "vtkPVView.h"
#include "vtkParallelRayCastMapper.h"
#include "vtkStreamingDemandDrivenPipeline.h"

namespace
{
// Whether `algorithm` or anything upstream of it executes collectively: vtkMPIImageReader
// (ParaView's raw image reader under MPI, inside a vtkFileSeriesReader) splits the controller
// and opens the file with MPI-IO on every rank together. The mapper's slab reads happen inside
// the render, rank by rank, where such a reader would wait for ranks that never come.
bool ExecutesCollectively(vtkAlgorithm* algorithm, int depth = 0)
{
  if (!algorithm || depth > 64)
  {
    return false;
  }
  if (algorithm->IsA("vtkMPIImageReader"))
  {
    return true;
  }
  if (vtkMetaReader* meta = vtkMetaReader::SafeDownCast(algorithm))
  {
    if (ExecutesCollectively(meta->GetReader(), depth + 1))
    {
      return true;
    }
  }
  for (int port = 0; port < algorithm->GetNumberOfInputPorts(); ++port)
  {
    for (int c = 0; c < algorithm->GetNumberOfInputConnections(port); ++c)
    {
      if (ExecutesCollectively(algorithm->GetInputAlgorithm(port, c), depth + 1))
      {
        return true;
      }
    }
  }
  return false;
}
}

vtkStandardNewMacro(vtkPARCVolumeRepresentation);

//------------------------------------------------------------------------------
vtkPARCVolumeRepresentation::vtkPARCVolumeRepresentation()
{
  this->VolumeMapper = vtkSmartPointer<vtkParallelRayCastMapper>::New();
}

//------------------------------------------------------------------------------
vtkPARCVolumeRepresentation::~vtkPARCVolumeRepresentation() = default;

//------------------------------------------------------------------------------
vtkParallelRayCastMapper* vtkPARCVolumeRepresentation::GetParallelRayCastMapper()
{
  return static_cast<vtkParallelRayCastMapper*>(this->VolumeMapper.GetPointer());
}

//------------------------------------------------------------------------------
int vtkPARCVolumeRepresentation::FillInputPortInformation(int port, vtkInformation* info)
{
  // Any data object: RequestData names what is wrong with one that is not an image, rather
  // than the pipeline's generic type error.
  this->Superclass::FillInputPortInformation(port, info);
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  return 1;
}

//------------------------------------------------------------------------------
bool vtkPARCVolumeRepresentation::UseSlabs()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (this->ParallelMode != PARC_SLABS || !controller || controller->GetNumberOfProcesses() < 2 ||
    this->GetNumberOfInputConnections(0) == 0)
  {
    this->WarnedCollective = false;
    return false;
  }
  if (ExecutesCollectively(this->GetInputAlgorithm(0, 0)))
  {
    if (!this->WarnedCollective)
    {
      this->WarnedCollective = true;
      vtkWarningMacro("PARC Slabs: the input comes from a collective reader (vtkMPIImageReader, "
                      "ParaView's raw image reader under MPI), which cannot read each rank's "
                      "slab on its own inside a render. Rendering the pieces ParaView "
                      "distributed instead (ParallelMode 'ParaView Pieces'), composited in "
                      "visibility order by ParaView; for balanced slabs read the volume with a "
                      "reader that is not collective, e.g. XML image data (.vti).");
    }
    return false;
  }
  this->WarnedCollective = false;
  return true;
}

//------------------------------------------------------------------------------
int vtkPARCVolumeRepresentation::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->Superclass::RequestUpdateExtent(request, inputVector, outputVector);
  if (!this->UseSlabs() || inputVector[0]->GetNumberOfInformationObjects() == 0)
  {
    return 1;
  }
  // The mapper reads the same upstream output with its own slab request. Asking here for
  // ParaView's piece instead would make the reader alternate between the two extents and read
  // twice per update; ask for what it already holds (the mapper's last slab), so that only the
  // mapper's requests move it.
  vtkInformation* info = inputVector[0]->GetInformationObject(0);
  vtkImageData* current = vtkImageData::SafeDownCast(info->Get(vtkDataObject::DATA_OBJECT()));
  int whole[6];
  if (current && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    const int* ext = current->GetExtent();
    bool inside = true;
    for (int a = 0; a < 3; ++a)
    {
      inside = inside && ext[2 * a] <= ext[2 * a + 1] && ext[2 * a] >= whole[2 * a] &&
        ext[2 * a + 1] <= whole[2 * a + 1];
    }
    if (inside)
    {
      info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), current->GetExtent(), 6);
      info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(vtkStreamingDemandDrivenPipeline::EXACT_EXTENT(), 1);
    }
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkPARCVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->ValidInput = true;
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
    if (input && !vtkImageData::SafeDownCast(input))
    {
      vtkErrorMacro("PARC Ray Cast renders image data (one vtkImageData with one-component point "
                    "scalars); the input is a "
        << input->GetClassName() << ". Nothing is drawn; use another representation.");
      this->ValidInput = false;
      // No cache of it: the base class would hand it to the mapper.
      return this->vtkVolumeRepresentation::RequestData(request, inputVector, outputVector);
    }
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkPARCVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->ValidInput && request_type == vtkPVView::REQUEST_UPDATE())
  {
    // Nothing to deliver or render; the error was given in RequestData.
    return 0;
  }
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_RENDER())
  {
    vtkParallelRayCastMapper* mapper = this->GetParallelRayCastMapper();
    if (this->UseSlabs())
    {
      // Straight from upstream: the mapper asks it for this rank's balanced slab, and
      // composites the ranks itself (onto rank 0; ParaView's compositing then adds the other
      // ranks' empty images).
      mapper->SetController(vtkMultiProcessController::GetGlobalController());
      mapper->SetInputConnection(this->GetInputConnection(0, 0));
    }
    else
    {
      // The piece ParaView delivered (the base class connected it), rendered serially; ParaView
      // composites the ranks in visibility order.
      mapper->SetController(nullptr);
    }
    this->Actor->SetVisibility(this->Actor->GetVisibility() && this->ValidInput);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetParallelMode(int mode)
{
  mode = mode == PARAVIEW_PIECES ? PARAVIEW_PIECES : PARC_SLABS;
  if (mode != this->ParallelMode)
  {
    this->ParallelMode = mode;
    this->MarkModified();
  }
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetPARCLevel(int level)
{
  this->GetParallelRayCastMapper()->SetPARCLevel(level);
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetSkipEmptySpace(bool skip)
{
  this->GetParallelRayCastMapper()->SetSkipEmptySpace(skip);
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetSampleDistance(double distance)
{
  this->GetParallelRayCastMapper()->SetSampleDistance(distance);
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetEarlyRayTermination(bool terminate)
{
  this->GetParallelRayCastMapper()->SetEarlyRayTermination(terminate);
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetPartitionMethod(int method)
{
  this->GetParallelRayCastMapper()->SetPartitionMethod(method);
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::SetCompositeMethod(int method)
{
  this->GetParallelRayCastMapper()->SetCompositeMethod(method);
}

//------------------------------------------------------------------------------
void vtkPARCVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent
     << "ParallelMode: " << (this->ParallelMode == PARC_SLABS ? "PARC_SLABS" : "PARAVIEW_PIECES")
     << "\n";
  os << indent << "ValidInput: " << this->ValidInput << "\n";
}
