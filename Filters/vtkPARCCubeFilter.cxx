// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCubeFilter.h"

#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCSlabLayout.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <vector>

vtkStandardNewMacro(vtkPARCCubeFilter);
vtkCxxSetObjectMacro(vtkPARCCubeFilter, OpacityFunction, vtkPiecewiseFunction);

namespace
{
// Corner c of a cube is (c & 1 ? x1 : x0, c & 2 ? y1 : y0, c & 4 ? z1 : z0). Each face lists
// its corners counter-clockwise seen from outside, so normals point out of the cube.
constexpr int FaceCorners[6][4] = {
  { 0, 4, 6, 2 }, // -x
  { 1, 3, 7, 5 }, // +x
  { 0, 1, 5, 4 }, // -y
  { 2, 6, 7, 3 }, // +y
  { 0, 2, 3, 1 }, // -z
  { 4, 5, 7, 6 }, // +z
};

// Per-cube ranges of the owned cubes from an input block with extent `ext` in `wext`.
template <typename T>
void ComputeRanges(const T* data, const int ext[6], const int wext[6],
  const std::array<int, 3>& begin, const std::array<int, 3>& end, vtkparc::CubeRanges& ranges)
{
  vtkparc::SampleBlock<T> block;
  block.Data = data;
  for (int a = 0; a < 3; ++a)
  {
    block.Offset[a] = ext[2 * a] - wext[2 * a];
    block.Dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
  }
  vtkparc::ComputeCubeRanges(block, begin, end, ranges);
}

// The non-empty cubes as boxes: a face mask per cube, then per cube slab counts, a prefix
// sum for write offsets, and a parallel fill into preallocated arrays (count, scan, fill as
// vtkFlyingEdges3D does). Corner positions are base + X[i] + Y[j] + Z[k] with per-axis
// tables, which is the index-to-physical map of the image (direction matrix included).
void BuildBoxes(const vtkparc::CubeLattice& L, const std::vector<std::uint8_t>& nonEmpty,
  bool boundaryOnly, const double base[3], const double spacing[3], const double direction[9],
  bool mirrored, vtkPolyData* output)
{
  const int nk = L.CubeDims[2];
  std::vector<std::uint8_t> faceMask(nonEmpty.size(), 0);
  std::vector<vtkIdType> slabBoxes(nk + 1, 0), slabFaces(nk + 1, 0);
  vtkSMPTools::For(0, nk,
    [&](vtkIdType k0, vtkIdType k1)
    {
      for (int k = static_cast<int>(k0); k < k1; ++k)
      {
        for (int j = 0; j < L.CubeDims[1]; ++j)
        {
          for (int i = 0; i < L.CubeDims[0]; ++i)
          {
            const std::int64_t c = L.CubeIndex(i, j, k);
            if (!nonEmpty[c])
            {
              continue;
            }
            // The renderer's rule for the faces that bound empty space (vtkparc::BoundaryFaceMask).
            const std::uint8_t mask =
              boundaryOnly ? vtkparc::BoundaryFaceMask(L, nonEmpty, i, j, k) : 0x3f;
            faceMask[c] = mask;
            if (mask)
            {
              ++slabBoxes[k + 1];
              for (int f = 0; f < 6; ++f)
              {
                slabFaces[k + 1] += (mask >> f) & 1;
              }
            }
          }
        }
      }
    });
  for (int k = 0; k < nk; ++k)
  {
    slabBoxes[k + 1] += slabBoxes[k];
    slabFaces[k + 1] += slabFaces[k];
  }
  const vtkIdType boxes = slabBoxes[nk], faces = slabFaces[nk];

  std::vector<double> axis[3];
  for (int a = 0; a < 3; ++a)
  {
    axis[a].resize(3 * static_cast<std::size_t>(L.SampleDims[a]));
    for (int s = 0; s < L.SampleDims[a]; ++s)
    {
      for (int r = 0; r < 3; ++r)
      {
        axis[a][3 * s + r] = direction[3 * r + a] * spacing[a] * s;
      }
    }
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(8 * boxes);
  vtkNew<vtkIdTypeArray> offsets, connectivity, cubeIndex;
  cubeIndex->SetName("CubeIndex");
  offsets->SetNumberOfValues(faces + 1);
  connectivity->SetNumberOfValues(4 * faces);
  cubeIndex->SetNumberOfValues(faces);
  double* xyz = static_cast<double*>(points->GetVoidPointer(0));
  vtkIdType* off = offsets->GetPointer(0);
  vtkIdType* conn = connectivity->GetPointer(0);
  vtkIdType* ids = cubeIndex->GetPointer(0);
  off[faces] = 4 * faces;
  vtkSMPTools::For(0, nk,
    [&](vtkIdType k0, vtkIdType k1)
    {
      for (int k = static_cast<int>(k0); k < k1; ++k)
      {
        vtkIdType box = slabBoxes[k], face = slabFaces[k];
        const int z[2] = { L.FirstSample(2, k), L.LastSample(2, k) };
        for (int j = 0; j < L.CubeDims[1]; ++j)
        {
          const int y[2] = { L.FirstSample(1, j), L.LastSample(1, j) };
          for (int i = 0; i < L.CubeDims[0]; ++i)
          {
            const std::int64_t c = L.CubeIndex(i, j, k);
            const std::uint8_t mask = faceMask[c];
            if (!mask)
            {
              continue;
            }
            const int x[2] = { L.FirstSample(0, i), L.LastSample(0, i) };
            for (int corner = 0; corner < 8; ++corner)
            {
              const double* px = &axis[0][3 * x[corner & 1]];
              const double* py = &axis[1][3 * y[(corner >> 1) & 1]];
              const double* pz = &axis[2][3 * z[(corner >> 2) & 1]];
              double* out = xyz + 3 * (8 * box + corner);
              for (int r = 0; r < 3; ++r)
              {
                out[r] = base[r] + px[r] + py[r] + pz[r];
              }
            }
            for (int f = 0; f < 6; ++f)
            {
              if ((mask >> f) & 1)
              {
                for (int v = 0; v < 4; ++v)
                {
                  conn[4 * face + v] = 8 * box + FaceCorners[f][mirrored ? 3 - v : v];
                }
                off[face] = 4 * face;
                ids[face] = static_cast<vtkIdType>(c);
                ++face;
              }
            }
            ++box;
          }
        }
      }
    });
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  output->SetPoints(points);
  output->SetPolys(polys);
  output->GetCellData()->AddArray(cubeIndex);
}
} // anonymous namespace

//------------------------------------------------------------------------------
class vtkPARCCubeFilter::vtkInternals
{
public:
  vtkparc::CubeRanges Ranges;
  std::vector<std::uint8_t> NonEmpty;
  bool HaveRanges = false;

  // What the cached ranges were computed from; any change means reading the voxels again.
  vtkDataArray* CachedArray = nullptr; // compared, never dereferenced
  vtkMTimeType CachedArrayMTime = 0;
  vtkMTimeType CachedImageMTime = 0;
  std::array<int, 6> CachedExtent{};
  std::array<int, 6> CachedWholeExtent{};
  std::array<int, 3> CachedOwnedBegin{}, CachedOwnedEnd{};

  vtkSmartPointer<vtkIdTypeArray> SlabCounts[3];
  vtkSmartPointer<vtkImageData> RangeImage;

  // Geometry of the lattice's first sample, for the cube range image.
  double FirstSampleOrigin[3] = { 0, 0, 0 };
  double Spacing[3] = { 1, 1, 1 };
  double Direction[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };

  // Pieces own slabs of the lattice along z.
  static vtkparc::SlabLayout Layout(const int wholeExtent[6], const vtkparc::CubeLattice& lattice)
  {
    vtkparc::SlabLayout layout;
    layout.Lattice = lattice;
    std::copy(wholeExtent, wholeExtent + 6, layout.WholeExtent.begin());
    layout.Axis = 2;
    return layout;
  }

  // The lattice for a whole extent, from Level or CubeSize.
  static bool MakeLattice(
    vtkPARCCubeFilter* self, const int wholeExtent[6], vtkparc::CubeLattice& lattice)
  {
    const int dims[3] = { wholeExtent[1] - wholeExtent[0] + 1, wholeExtent[3] - wholeExtent[2] + 1,
      wholeExtent[5] - wholeExtent[4] + 1 };
    const int* size = self->CubeSize;
    const int set = (size[0] > 0) + (size[1] > 0) + (size[2] > 0);
    if (set != 0 && set != 3)
    {
      vtkErrorWithObjectMacro(self, << "CubeSize (" << size[0] << ", " << size[1] << ", " << size[2]
                                    << ") must be all >= 1, or all 0 to use Level.");
      return false;
    }
    if (size[0] < 0 || size[1] < 0 || size[2] < 0)
    {
      vtkErrorWithObjectMacro(self, << "CubeSize must not be negative.");
      return false;
    }
    try
    {
      lattice = set == 3 ? vtkparc::CubeLattice::FromCubeSize(dims, size)
                         : vtkparc::CubeLattice::FromLevel(dims, self->Level);
    }
    catch (const std::exception& e)
    {
      vtkErrorWithObjectMacro(self, << "Bad lattice for whole extent: " << e.what());
      return false;
    }
    return true;
  }
};

//------------------------------------------------------------------------------
vtkPARCCubeFilter::vtkPARCCubeFilter()
  : LowThreshold(VTK_DOUBLE_MIN)
  , HighThreshold(VTK_DOUBLE_MAX)
  , Internals(new vtkInternals)
{
  vtkparc::EnsureThreadedSMPBackend();
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

//------------------------------------------------------------------------------
vtkPARCCubeFilter::~vtkPARCCubeFilter()
{
  this->SetOpacityFunction(nullptr);
  delete this->Internals;
}

//------------------------------------------------------------------------------
vtkMTimeType vtkPARCCubeFilter::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->OpacityFunction)
  {
    t = std::max(t, this->OpacityFunction->GetMTime());
  }
  return t;
}

//------------------------------------------------------------------------------
int vtkPARCCubeFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
int vtkPARCCubeFilter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (!inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return 1;
  }
  int wext[6];
  inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), wext);
  vtkparc::CubeLattice lattice;
  if (wext[0] > wext[1] || wext[2] > wext[3] || wext[4] > wext[5] ||
    !vtkInternals::MakeLattice(this, wext, lattice))
  {
    return 1; // RequestData reports it
  }
  const int piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  const int pieces = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  const vtkparc::SlabLayout layout = vtkInternals::Layout(wext, lattice);
  int kBegin, kEnd;
  layout.EvenSlabs(piece, pieces, kBegin, kEnd);
  int uext[6];
  layout.SampleExtent(kBegin, kEnd, 0, uext);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), uext, 6);
  // The extent already is this piece: ask upstream for it as one piece, or a structured
  // producer would split it again by the piece number the executive forwards.
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkPARCCubeFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInternals& internals = *this->Internals;
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  this->NumberOfNonEmptyCubes = 0;
  internals.RangeImage = nullptr;
  for (auto& counts : internals.SlabCounts)
  {
    counts = nullptr;
  }
  if (!this->UseOpacityFunction &&
    (std::isnan(this->LowThreshold) || std::isnan(this->HighThreshold)))
  {
    vtkErrorMacro(<< "The thresholds [" << this->LowThreshold << ", " << this->HighThreshold
                  << "] are not numbers (NaN): no sample could meet them; set LowThreshold and "
                  << "HighThreshold to numbers.");
    return 0;
  }
  if (!input || !output)
  {
    vtkErrorMacro(<< "No input image.");
    return 0;
  }

  int wext[6];
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), wext);
  }
  else
  {
    input->GetExtent(wext);
  }
  if (wext[0] > wext[1] || wext[2] > wext[3] || wext[4] > wext[5])
  {
    vtkErrorMacro(<< "The input's whole extent (" << wext[0] << ", " << wext[1] << ", " << wext[2]
                  << ", " << wext[3] << ", " << wext[4] << ", " << wext[5] << ") is empty.");
    return 0;
  }
  vtkparc::CubeLattice lattice;
  if (!vtkInternals::MakeLattice(this, wext, lattice))
  {
    return 0;
  }
  const double* spacing = input->GetSpacing();
  if (!(spacing[0] > 0 && spacing[1] > 0 && spacing[2] > 0))
  {
    vtkErrorMacro(<< "The input's spacing (" << spacing[0] << ", " << spacing[1] << ", "
                  << spacing[2] << ") must be positive.");
    return 0;
  }

  const int piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  const int pieces = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  std::array<int, 3> ownedBegin{ { 0, 0, 0 } };
  std::array<int, 3> ownedEnd{ { lattice.CubeDims[0], lattice.CubeDims[1], 0 } };
  vtkInternals::Layout(wext, lattice)
    .EvenSlabs(pieces > 0 ? piece : 0, pieces > 0 ? pieces : 1, ownedBegin[2], ownedEnd[2]);
  const bool ownsCubes = ownedBegin[2] < ownedEnd[2];

  vtkDataArray* scalars = nullptr;
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (ownsCubes)
  {
    scalars = this->GetInputArrayToProcess(0, inputVector, association);
    if (!scalars)
    {
      vtkErrorMacro(<< "The input has no point scalars to classify (set the array to process).");
      return 0;
    }
    if (association != vtkDataObject::FIELD_ASSOCIATION_POINTS)
    {
      vtkErrorMacro(<< "Array '" << (scalars->GetName() ? scalars->GetName() : "")
                    << "' is not point data; PARC cubes are built from point (sample) scalars.");
      return 0;
    }
    if (scalars->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro(<< "Array '" << (scalars->GetName() ? scalars->GetName() : "") << "' has "
                    << scalars->GetNumberOfComponents() << " components; exactly 1 is needed.");
      return 0;
    }
  }

  // ---- per-cube ranges: reuse them unless the voxels or the lattice changed
  std::array<int, 6> ext;
  input->GetExtent(ext.data());
  std::array<int, 6> wholeExtent{ { wext[0], wext[1], wext[2], wext[3], wext[4], wext[5] } };
  const bool reuse = internals.HaveRanges && internals.Ranges.Lattice == lattice &&
    internals.CachedArray == scalars && scalars &&
    internals.CachedArrayMTime == scalars->GetMTime() &&
    internals.CachedImageMTime == input->GetMTime() && internals.CachedExtent == ext &&
    internals.CachedWholeExtent == wholeExtent && internals.CachedOwnedBegin == ownedBegin &&
    internals.CachedOwnedEnd == ownedEnd;
  if (!reuse)
  {
    internals.HaveRanges = false;
    internals.Ranges.Reset(lattice);
    if (ownsCubes)
    {
      if (static_cast<vtkIdType>(scalars->GetNumberOfTuples()) != input->GetNumberOfPoints())
      {
        vtkErrorMacro(<< "The scalars have " << scalars->GetNumberOfTuples() << " tuples for "
                      << input->GetNumberOfPoints() << " points.");
        return 0;
      }
      try
      {
        switch (scalars->GetDataType())
        {
          vtkTemplateMacro(ComputeRanges(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)),
            ext.data(), wext, ownedBegin, ownedEnd, internals.Ranges));
          default:
            vtkErrorMacro(<< "Unsupported scalar type " << scalars->GetDataTypeAsString() << ".");
            return 0;
        }
      }
      catch (const std::exception& e)
      {
        vtkErrorMacro(<< "The input does not hold the samples this piece needs: " << e.what());
        return 0;
      }
    }
    internals.HaveRanges = true;
    internals.CachedArray = scalars;
    internals.CachedArrayMTime = scalars ? scalars->GetMTime() : 0;
    internals.CachedImageMTime = input->GetMTime();
    internals.CachedExtent = ext;
    internals.CachedWholeExtent = wholeExtent;
    internals.CachedOwnedBegin = ownedBegin;
    internals.CachedOwnedEnd = ownedEnd;
  }

  // ---- classification
  vtkparc::OpacitySupport support;
  if (this->UseOpacityFunction)
  {
    if (!this->OpacityFunction)
    {
      vtkErrorMacro(<< "UseOpacityFunction is on but no OpacityFunction is set.");
      return 0;
    }
    std::vector<vtkparc::OpacityNode> nodes(this->OpacityFunction->GetSize());
    for (int i = 0; i < this->OpacityFunction->GetSize(); ++i)
    {
      double v[4];
      this->OpacityFunction->GetNodeValue(i, v);
      nodes[i] = { v[0], v[1], v[2], v[3] };
    }
    support = vtkparc::OpacitySupport::FromPiecewiseFunction(
      nodes, this->OpacityFunction->GetClamping() != 0);
  }
  else
  {
    support = vtkparc::OpacitySupport::FromThresholds(this->LowThreshold, this->HighThreshold);
  }
  this->NumberOfNonEmptyCubes =
    vtkparc::ClassifyCubes(internals.Ranges, support, internals.NonEmpty);

  // ---- geometry of the lattice's first sample, for output points and the range image
  input->TransformIndexToPhysicalPoint(wext[0], wext[2], wext[4], internals.FirstSampleOrigin);
  for (int a = 0; a < 3; ++a)
  {
    internals.Spacing[a] = spacing[a];
  }
  vtkMatrix3x3* direction = input->GetDirectionMatrix();
  for (int i = 0; i < 9; ++i)
  {
    internals.Direction[i] = direction->GetData()[i];
  }
  // A mirroring direction matrix turns outward quads inward: reverse them to compensate.
  const bool mirrored = direction->Determinant() < 0;

  // ---- boxes
  BuildBoxes(lattice, internals.NonEmpty, this->BoundaryFacesOnly, internals.FirstSampleOrigin,
    internals.Spacing, internals.Direction, mirrored, output);
  const vtkparc::CubeLattice& L = lattice;
  const std::vector<std::uint8_t>& nonEmpty = internals.NonEmpty;

  // ---- field data: slab counts and the lattice, for the balancer and for reports
  vtkFieldData* fd = output->GetFieldData();
  const char* names[3] = { "SlabCountsX", "SlabCountsY", "SlabCountsZ" };
  for (int a = 0; a < 3; ++a)
  {
    const std::vector<std::int64_t> counts = vtkparc::CountSlabs(L, nonEmpty, a);
    vtkNew<vtkIdTypeArray> arr;
    arr->SetName(names[a]);
    arr->SetNumberOfValues(static_cast<vtkIdType>(counts.size()));
    for (std::size_t s = 0; s < counts.size(); ++s)
    {
      arr->SetValue(static_cast<vtkIdType>(s), static_cast<vtkIdType>(counts[s]));
    }
    fd->AddArray(arr);
    internals.SlabCounts[a] = arr;
  }
  auto addInts = [fd](const char* name, const int* v, int n)
  {
    vtkNew<vtkIntArray> arr;
    arr->SetName(name);
    arr->SetNumberOfValues(n);
    for (int i = 0; i < n; ++i)
    {
      arr->SetValue(i, v[i]);
    }
    fd->AddArray(arr);
  };
  addInts("CubeDimensions", L.CubeDims.data(), 3);
  addInts("CubeSize", L.CubeSize.data(), 3);
  addInts("WholeExtent", wext, 6);
  vtkNew<vtkIdTypeArray> total;
  total->SetName("NumberOfNonEmptyCubes");
  total->InsertNextValue(this->NumberOfNonEmptyCubes);
  fd->AddArray(total);
  return 1;
}

//------------------------------------------------------------------------------
vtkIdTypeArray* vtkPARCCubeFilter::GetSlabCounts(int axis)
{
  if (axis < 0 || axis > 2)
  {
    vtkErrorMacro(<< "Slab axis " << axis << " is not 0, 1 or 2.");
    return nullptr;
  }
  return this->Internals->SlabCounts[axis];
}

//------------------------------------------------------------------------------
void vtkPARCCubeFilter::GetCubeDimensions(int dims[3]) const
{
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = this->Internals->HaveRanges ? this->Internals->Ranges.Lattice.CubeDims[a] : 0;
  }
}

//------------------------------------------------------------------------------
void vtkPARCCubeFilter::GetCubeSizeInUse(int size[3]) const
{
  for (int a = 0; a < 3; ++a)
  {
    size[a] = this->Internals->HaveRanges ? this->Internals->Ranges.Lattice.CubeSize[a] : 0;
  }
}

//------------------------------------------------------------------------------
vtkImageData* vtkPARCCubeFilter::GetCubeRangeImage()
{
  vtkInternals& internals = *this->Internals;
  if (!internals.HaveRanges || !internals.SlabCounts[0])
  {
    return nullptr;
  }
  if (!internals.RangeImage)
  {
    const vtkparc::CubeLattice& L = internals.Ranges.Lattice;
    vtkNew<vtkImageData> image;
    image->SetExtent(0, L.CubeDims[0] - 1, 0, L.CubeDims[1] - 1, 0, L.CubeDims[2] - 1);
    image->SetOrigin(internals.FirstSampleOrigin);
    image->SetSpacing(L.CubeSize[0] * internals.Spacing[0], L.CubeSize[1] * internals.Spacing[1],
      L.CubeSize[2] * internals.Spacing[2]);
    image->SetDirectionMatrix(internals.Direction);
    const vtkIdType n = static_cast<vtkIdType>(L.GetNumberOfCubes());
    vtkNew<vtkDoubleArray> mins, maxs;
    vtkNew<vtkUnsignedCharArray> flags;
    mins->SetName("CubeMinimum");
    maxs->SetName("CubeMaximum");
    flags->SetName("NonEmpty");
    mins->SetNumberOfValues(n);
    maxs->SetNumberOfValues(n);
    flags->SetNumberOfValues(n);
    for (vtkIdType c = 0; c < n; ++c)
    {
      mins->SetValue(c, internals.Ranges.Minimum[c]);
      maxs->SetValue(c, internals.Ranges.Maximum[c]);
      flags->SetValue(c, internals.NonEmpty[c]);
    }
    image->GetPointData()->AddArray(mins);
    image->GetPointData()->AddArray(maxs);
    image->GetPointData()->SetScalars(flags);
    internals.RangeImage = image;
  }
  return internals.RangeImage;
}

//------------------------------------------------------------------------------
void vtkPARCCubeFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Level: " << this->Level << "\n";
  os << indent << "CubeSize: (" << this->CubeSize[0] << ", " << this->CubeSize[1] << ", "
     << this->CubeSize[2] << ")\n";
  os << indent << "LowThreshold: " << this->LowThreshold << "\n";
  os << indent << "HighThreshold: " << this->HighThreshold << "\n";
  os << indent << "UseOpacityFunction: " << this->UseOpacityFunction << "\n";
  os << indent << "OpacityFunction: " << this->OpacityFunction << "\n";
  os << indent << "BoundaryFacesOnly: " << this->BoundaryFacesOnly << "\n";
  os << indent << "NumberOfNonEmptyCubes: " << this->NumberOfNonEmptyCubes << "\n";
}
