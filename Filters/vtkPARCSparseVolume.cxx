// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSparseVolume.h"

#include "vtkDataObject.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationDoubleVectorKey.h"
#include "vtkInformationIntegerKey.h"
#include "vtkInformationIntegerVectorKey.h"
#include "vtkInformationObjectBaseKey.h"
#include "vtkObjectFactory.h"

#include <vector>

vtkStandardNewMacro(vtkPARCSparseVolume);
vtkInformationKeyRestrictedMacro(vtkPARCSparseVolume, REQUEST_CUBE_SIZE, IntegerVector, 3);
vtkInformationKeyRestrictedMacro(vtkPARCSparseVolume, REQUEST_CUBE_EXTENT, IntegerVector, 6);
vtkInformationKeyMacro(vtkPARCSparseVolume, REQUEST_LOAD_SUPPORT, DoubleVector);
vtkInformationKeyMacro(vtkPARCSparseVolume, REQUEST_BRICK_APRON, Integer);
vtkInformationKeyMacro(vtkPARCSparseVolume, SPARSE_SOURCE, Integer);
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

void vtkPARCSparseVolume::SetLoadRequest(
  vtkInformation* info, const vtkparc::OpacitySupport* support)
{
  if (!info)
  {
    return;
  }
  if (!support)
  {
    info->Remove(REQUEST_LOAD_SUPPORT());
    return;
  }
  const auto& intervals = support->GetIntervals();
  std::vector<double> values{ static_cast<double>(intervals.size()) };
  for (const auto& v : intervals)
  {
    values.insert(values.end(),
      { v.Low, v.High, static_cast<double>((v.LowClosed ? 1 : 0) | (v.HighClosed ? 2 : 0)) });
  }
  info->Set(REQUEST_LOAD_SUPPORT(), values.data(), static_cast<int>(values.size()));
}

bool vtkPARCSparseVolume::GetLoadRequest(vtkInformation* info, vtkparc::OpacitySupport& support)
{
  if (!info || !info->Has(REQUEST_LOAD_SUPPORT()))
  {
    return false;
  }
  const int n = info->Length(REQUEST_LOAD_SUPPORT());
  const double* values = info->Get(REQUEST_LOAD_SUPPORT());
  const int count = n > 0 ? static_cast<int>(values[0]) : -1;
  if (count < 0 || n != 1 + 3 * count)
  {
    return false; // not ours: every brick, the safe answer
  }
  std::vector<vtkparc::ValueInterval> intervals;
  for (int i = 0; i < count; ++i)
  {
    const double* v = values + 1 + 3 * i;
    const int flags = static_cast<int>(v[2]);
    intervals.push_back({ v[0], v[1], (flags & 1) != 0, (flags & 2) != 0 });
  }
  support = vtkparc::OpacitySupport::FromIntervals(std::move(intervals));
  return true;
}

void vtkPARCSparseVolume::SetLoadedFor(const vtkparc::OpacitySupport* support)
{
  this->LoadedAll = support == nullptr;
  this->LoadedSupport = support ? *support : vtkparc::OpacitySupport();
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
  os << indent << "BrickApron: " << this->GetBrickApron() << "\n";
  os << indent << "LoadedFor: ";
  if (this->LoadedAll)
  {
    os << "every varying cube\n";
  }
  else
  {
    for (const auto& v : this->LoadedSupport.GetIntervals())
    {
      os << (v.LowClosed ? "[" : "(") << v.Low << ", " << v.High << (v.HighClosed ? "] " : ") ");
    }
    os << (this->LoadedSupport.IsEmpty() ? "no cube\n" : "\n");
  }
  os << indent << "MemoryBytes: " << this->GetMemoryBytes() << "\n";
}
