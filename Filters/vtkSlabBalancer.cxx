// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkSlabBalancer.h"

#include "vtkPARCDistributedPartition.h"
#include "vtkPARCSlabLayout.h"
#include "vtkPARCSlabPartition.h"

#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"

#include <algorithm>
#include <exception>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkSlabBalancer);
vtkCxxSetObjectMacro(vtkSlabBalancer, SlabCosts, vtkDataArray);
vtkCxxSetObjectMacro(vtkSlabBalancer, Controller, vtkMultiProcessController);

//------------------------------------------------------------------------------
class vtkSlabBalancer::vtkInternals
{
public:
  vtkparc::SlabPartition Partition;
  int Axis = 2;
  int WholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  int SlabWidth = 1;

  void Clear() { this->Partition = vtkparc::SlabPartition(); }
  bool Valid(int piece) const { return piece >= 0 && piece < this->Partition.GetNumberOfPieces(); }

  void Extent(int piece, int ext[6]) const
  {
    // The lattice the costs came from, as far as the extent needs it: slabs of SlabWidth
    // samples along the axis. [a w, b w]: the shared last sample is the overlap
    // interpolation needs.
    int cubeSize[3] = { 1, 1, 1 };
    cubeSize[this->Axis] = this->SlabWidth;
    try
    {
      vtkparc::SlabLayout::FromCubeSize(this->WholeExtent, cubeSize, this->Axis)
        .SampleExtent(this->Partition.Cuts[piece], this->Partition.Cuts[piece + 1], 0, ext);
    }
    catch (const std::exception&)
    {
      const int empty[6] = { 0, -1, 0, -1, 0, -1 }; // no extent: the whole extent is empty
      std::copy(empty, empty + 6, ext);
    }
  }
};

//------------------------------------------------------------------------------
vtkSlabBalancer::vtkSlabBalancer()
  : Internals(new vtkInternals)
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

//------------------------------------------------------------------------------
vtkSlabBalancer::~vtkSlabBalancer()
{
  this->SetSlabCosts(nullptr);
  this->SetController(nullptr);
  delete this->Internals;
}

//------------------------------------------------------------------------------
vtkMTimeType vtkSlabBalancer::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->SlabCosts)
  {
    t = std::max(t, this->SlabCosts->GetMTime());
  }
  return t;
}

//------------------------------------------------------------------------------
const char* vtkSlabBalancer::GetMethodAsString()
{
  switch (this->Method)
  {
    case NAIVE:
      return "Naive";
    case MIN_MAX:
      return "MinMax";
    default:
      return "MinSquaredDeviation";
  }
}

//------------------------------------------------------------------------------
int vtkSlabBalancer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkSlabBalancer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInternals& internals = *this->Internals;
  internals.Clear();
  vtkTable* output = vtkTable::GetData(outputVector);
  // Local checks only set `ok`: a distributed update must still reach the collectives below.
  bool ok = true;
  if (this->SlabAxis < 0 || this->SlabAxis > 2)
  {
    vtkErrorMacro(<< "SlabAxis " << this->SlabAxis << " is not 0, 1 or 2.");
    ok = false;
  }
  if (this->NumberOfPieces < 1)
  {
    vtkErrorMacro(<< "NumberOfPieces is " << this->NumberOfPieces << "; it must be at least 1.");
    ok = false;
  }

  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int requestPieces =
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  const int requestPiece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  vtkDataObject* input =
    this->GetNumberOfInputConnections(0) > 0 ? vtkDataObject::GetData(inputVector[0]) : nullptr;
  const bool distributed =
    input && requestPieces > 1 && this->Controller && this->Controller->GetNumberOfProcesses() > 1;

  std::vector<double> values;
  int wext[6] = { 0, -1, 0, -1, 0, -1 };
  int width = 1;
  ok = ok && this->GatherCosts(input, values, wext, width);
  // Distributed: every rank takes part in the collectives, also after a local error, so none
  // waits forever; the costs are summed over the ranks first.
  std::string problem;
  if (!vtkparc::PartitionSlabsOverRanks(distributed ? this->Controller : nullptr, ok, values,
        this->NumberOfPieces, static_cast<vtkparc::PartitionMethod>(this->Method),
        internals.Partition, problem))
  {
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem << (distributed ? " No partition computed." : ""));
    }
    internals.Clear();
    return 0;
  }
  internals.Axis = this->SlabAxis;
  std::copy(wext, wext + 6, internals.WholeExtent);
  internals.SlabWidth = width;

  // ---- one row per piece (from piece 0 only when distributed: the rows are the same everywhere)
  if (distributed && requestPiece != 0)
  {
    return 1;
  }
  const int pieces = internals.Partition.GetNumberOfPieces();
  vtkNew<vtkIntArray> pieceColumn, firstColumn, endColumn, countColumn, extentColumn;
  vtkNew<vtkDoubleArray> costColumn;
  pieceColumn->SetName("Piece");
  firstColumn->SetName("FirstSlab");
  endColumn->SetName("EndSlab");
  countColumn->SetName("NumberOfSlabs");
  costColumn->SetName("Cost");
  extentColumn->SetName("Extent");
  extentColumn->SetNumberOfComponents(6);
  extentColumn->SetNumberOfTuples(pieces);
  for (int p = 0; p < pieces; ++p)
  {
    const int first = internals.Partition.Cuts[p];
    const int end = internals.Partition.Cuts[p + 1];
    pieceColumn->InsertNextValue(p);
    firstColumn->InsertNextValue(first);
    endColumn->InsertNextValue(end);
    countColumn->InsertNextValue(end - first);
    costColumn->InsertNextValue(internals.Partition.PieceCosts[p]);
    int ext[6];
    internals.Extent(p, ext);
    for (int c = 0; c < 6; ++c)
    {
      extentColumn->SetTypedComponent(p, c, ext[c]);
    }
  }
  output->AddColumn(pieceColumn);
  output->AddColumn(firstColumn);
  output->AddColumn(endColumn);
  output->AddColumn(countColumn);
  output->AddColumn(costColumn);
  output->AddColumn(extentColumn);
  return 1;
}

//------------------------------------------------------------------------------
bool vtkSlabBalancer::GatherCosts(
  vtkDataObject* input, std::vector<double>& values, int wext[6], int& width)
{
  vtkDataArray* costs = nullptr;
  if (input)
  {
    const char* names[3] = { "SlabCountsX", "SlabCountsY", "SlabCountsZ" };
    vtkFieldData* fd = input->GetFieldData();
    costs = fd ? fd->GetArray(names[this->SlabAxis]) : nullptr;
    vtkDataArray* extent = fd ? fd->GetArray("WholeExtent") : nullptr;
    vtkDataArray* cubeSize = fd ? fd->GetArray("CubeSize") : nullptr;
    if (!costs || !extent || extent->GetNumberOfValues() != 6 || !cubeSize ||
      cubeSize->GetNumberOfValues() != 3)
    {
      vtkErrorMacro(<< "The input has no '" << names[this->SlabAxis]
                    << "', 'WholeExtent' and 'CubeSize' field data; connect a vtkPARCCubeFilter.");
      return false;
    }
    for (int i = 0; i < 6; ++i)
    {
      wext[i] = static_cast<int>(extent->GetComponent(i, 0));
    }
    width = static_cast<int>(cubeSize->GetComponent(this->SlabAxis, 0));
  }
  else
  {
    costs = this->SlabCosts;
    if (!costs)
    {
      vtkErrorMacro(<< "No slab costs: connect a vtkPARCCubeFilter or call SetSlabCosts().");
      return false;
    }
    width = this->SlabWidth;
    std::copy(this->WholeExtent, this->WholeExtent + 6, wext);
    if (wext[0] > wext[1] || wext[2] > wext[3] || wext[4] > wext[5])
    {
      // Derived: the slabs along the axis, one sample across it.
      std::fill(wext, wext + 6, 0);
      wext[2 * this->SlabAxis + 1] =
        static_cast<int>(costs->GetNumberOfTuples()) * std::max(width, 1);
    }
  }
  if (costs->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< "Slab costs have " << costs->GetNumberOfComponents()
                  << " components; 1 is needed.");
    return false;
  }
  if (width < 1)
  {
    vtkErrorMacro(<< "SlabWidth " << width << " must be at least 1.");
    return false;
  }
  if (costs->GetNumberOfTuples() == 0)
  {
    vtkErrorMacro(<< "The slab costs" << (costs->GetName() ? " '" : "")
                  << (costs->GetName() ? costs->GetName() : "") << (costs->GetName() ? "'" : "")
                  << " are empty: at least one slab is needed.");
    return false;
  }
  values.resize(static_cast<std::size_t>(costs->GetNumberOfTuples()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    values[i] = costs->GetComponent(static_cast<vtkIdType>(i), 0);
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkSlabBalancer::GetNumberOfSlabs() const
{
  const auto& cuts = this->Internals->Partition.Cuts;
  return cuts.empty() ? 0 : cuts.back();
}

double vtkSlabBalancer::GetPieceCost(int piece) const
{
  return this->Internals->Valid(piece) ? this->Internals->Partition.PieceCosts[piece] : 0.0;
}

void vtkSlabBalancer::GetPieceSlabRange(int piece, int range[2]) const
{
  range[0] = range[1] = 0;
  if (this->Internals->Valid(piece))
  {
    range[0] = this->Internals->Partition.Cuts[piece];
    range[1] = this->Internals->Partition.Cuts[piece + 1];
  }
}

void vtkSlabBalancer::GetPieceExtent(int piece, int extent[6]) const
{
  if (!this->Internals->Valid(piece))
  {
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    std::copy(empty, empty + 6, extent);
    return;
  }
  this->Internals->Extent(piece, extent);
}

double vtkSlabBalancer::GetMaximumPieceCost() const
{
  return this->Internals->Partition.GetMaximumCost();
}

double vtkSlabBalancer::GetTotalCost() const
{
  return this->Internals->Partition.GetTotalCost();
}

double vtkSlabBalancer::GetImbalance() const
{
  return this->Internals->Partition.GetImbalance();
}

double vtkSlabBalancer::GetSquaredDeviation() const
{
  return this->Internals->Partition.GetSquaredDeviation();
}

//------------------------------------------------------------------------------
void vtkSlabBalancer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfPieces: " << this->NumberOfPieces << "\n";
  os << indent << "Method: " << this->GetMethodAsString() << "\n";
  os << indent << "SlabAxis: " << this->SlabAxis << "\n";
  os << indent << "SlabCosts: " << this->SlabCosts << "\n";
  os << indent << "WholeExtent: (" << this->WholeExtent[0] << ", " << this->WholeExtent[1] << ", "
     << this->WholeExtent[2] << ", " << this->WholeExtent[3] << ", " << this->WholeExtent[4] << ", "
     << this->WholeExtent[5] << ")\n";
  os << indent << "SlabWidth: " << this->SlabWidth << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
