// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSparseVolume.h"

#include "vtkDataObject.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerVectorKey.h"
#include "vtkInformationObjectBaseKey.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkPARCSparseVolume);
vtkInformationKeyRestrictedMacro(vtkPARCSparseVolume, REQUEST_CUBE_SIZE, IntegerVector, 3);
vtkInformationKeyRestrictedMacro(vtkPARCSparseVolume, REQUEST_CUBE_EXTENT, IntegerVector, 6);
vtkInformationKeyMacro(vtkPARCSparseVolume, DATA_OBJECT, ObjectBase);

vtkPARCSparseVolume::vtkPARCSparseVolume() = default;

vtkPARCSparseVolume::~vtkPARCSparseVolume()
{
  if (this->StandIn)
  {
    this->StandIn->Delete();
  }
}

vtkPARCSparseVolume* vtkPARCSparseVolume::GetData(vtkDataObject* data)
{
  return data ? vtkPARCSparseVolume::SafeDownCast(data->GetInformation()->Get(DATA_OBJECT()))
              : nullptr;
}

void vtkPARCSparseVolume::SetData(vtkDataObject* data, vtkPARCSparseVolume* volume)
{
  if (!data)
  {
    return;
  }
  if (volume)
  {
    data->GetInformation()->Set(DATA_OBJECT(), volume);
  }
  else
  {
    data->GetInformation()->Remove(DATA_OBJECT());
  }
}

vtkFloatArray* vtkPARCSparseVolume::GetScalarsStandIn()
{
  if (!this->StandIn)
  {
    this->StandIn = vtkFloatArray::New();
    this->StandIn->SetName(this->ScalarName.c_str());
  }
  return this->StandIn;
}

void vtkPARCSparseVolume::Modified()
{
  this->Superclass::Modified();
  if (this->StandIn)
  {
    this->StandIn->SetName(this->ScalarName.c_str());
    this->StandIn->Modified();
  }
}

double vtkPARCSparseVolume::GetMemoryBytes() const
{
  return static_cast<double>(this->Store.GetMemoryBytes()) +
    static_cast<double>(this->Ranges.Minimum.size() + this->Ranges.Maximum.size()) * sizeof(double);
}

void vtkPARCSparseVolume::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Extent: " << this->Extent[0] << " " << this->Extent[1] << " " << this->Extent[2]
     << " " << this->Extent[3] << " " << this->Extent[4] << " " << this->Extent[5] << "\n";
  os << indent << "CubeExtent: " << this->CubeExtent[0] << " " << this->CubeExtent[1] << " "
     << this->CubeExtent[2] << " " << this->CubeExtent[3] << " " << this->CubeExtent[4] << " "
     << this->CubeExtent[5] << "\n";
  os << indent << "ScalarRange: " << this->ScalarRange[0] << " " << this->ScalarRange[1] << "\n";
  os << indent << "ScalarName: " << this->ScalarName << "\n";
  os << indent << "CubeSize: " << this->GetCubeSize(0) << " " << this->GetCubeSize(1) << " "
     << this->GetCubeSize(2) << "\n";
  os << indent << "NumberOfBricks: " << this->GetNumberOfBricks() << "\n";
  os << indent << "MemoryBytes: " << this->GetMemoryBytes() << "\n";
}
