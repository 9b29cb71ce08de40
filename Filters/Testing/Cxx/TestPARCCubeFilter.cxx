// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// vtkPARCCubeFilter as a VTK algorithm: counts against a brute-force scan for every scalar
// type, re-classification without re-reading voxels, pieces, output geometry and field
// data, and bad input.
#include "PARCTestCheck.h"
#include "vtkPARCCubeFilter.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataNormals.h"
#include "vtkSmartPointer.h"
#include "vtkTestErrorObserver.h"
#include "vtkTrivialProducer.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace
{

// Sphere distance field: value = distance from the centre, so the cubes inside a shell are
// easy to reason about; stored as `type`.
vtkSmartPointer<vtkImageData> MakeSphere(
  int type, const int dims[3], const double origin[3], const double spacing[3])
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims[0], dims[1], dims[2]);
  image->SetOrigin(origin[0], origin[1], origin[2]);
  image->SetSpacing(spacing[0], spacing[1], spacing[2]);
  image->AllocateScalars(type, 1);
  vtkDataArray* s = image->GetPointData()->GetScalars();
  const double c[3] = { (dims[0] - 1) / 2.0, (dims[1] - 1) / 2.0, (dims[2] - 1) / 2.0 };
  vtkIdType id = 0;
  for (int z = 0; z < dims[2]; ++z)
  {
    for (int y = 0; y < dims[1]; ++y)
    {
      for (int x = 0; x < dims[0]; ++x, ++id)
      {
        const double r =
          std::sqrt((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]));
        s->SetComponent(id, 0, std::floor(r));
      }
    }
  }
  return image;
}

// Non-empty cubes by a direct scan of the samples, for the lattice of `level`.
vtkIdType BruteCount(
  vtkImageData* image, int level, double lo, double hi, std::vector<vtkIdType>* zCounts)
{
  int dims[3];
  image->GetDimensions(dims);
  vtkDataArray* s = image->GetPointData()->GetScalars();
  int c[3], n[3];
  for (int a = 0; a < 3; ++a)
  {
    const int cells = dims[a] - 1;
    c[a] = cells > 0 ? (cells + (1 << level) - 1) / (1 << level) : 1;
    n[a] = cells > 0 ? (cells + c[a] - 1) / c[a] : 1;
  }
  if (zCounts)
  {
    zCounts->assign(n[2], 0);
  }
  vtkIdType count = 0;
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      for (int i = 0; i < n[0]; ++i)
      {
        double mn = INFINITY, mx = -INFINITY;
        for (int z = k * c[2]; z <= std::min((k + 1) * c[2], dims[2] - 1); ++z)
        {
          for (int y = j * c[1]; y <= std::min((j + 1) * c[1], dims[1] - 1); ++y)
          {
            for (int x = i * c[0]; x <= std::min((i + 1) * c[0], dims[0] - 1); ++x)
            {
              const double v =
                s->GetComponent(x + dims[0] * (y + static_cast<vtkIdType>(dims[1]) * z), 0);
              mn = std::min(mn, v);
              mx = std::max(mx, v);
            }
          }
        }
        if (mx >= lo && mn <= hi)
        {
          ++count;
          if (zCounts)
          {
            ++(*zCounts)[k];
          }
        }
      }
    }
  }
  return count;
}

void TestAllTypes()
{
  const int dims[3] = { 21, 18, 25 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  const int types[] = { VTK_CHAR, VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT,
    VTK_INT, VTK_UNSIGNED_INT, VTK_LONG, VTK_UNSIGNED_LONG, VTK_LONG_LONG, VTK_UNSIGNED_LONG_LONG,
    VTK_FLOAT, VTK_DOUBLE };
  for (int type : types)
  {
    auto image = MakeSphere(type, dims, origin, spacing);
    for (int level = 0; level <= 4; ++level)
    {
      vtkNew<vtkPARCCubeFilter> f;
      f->SetInputData(image);
      f->SetLevel(level);
      f->SetLowThreshold(6);
      f->SetHighThreshold(8);
      f->Update();
      std::vector<vtkIdType> z;
      const vtkIdType expected = BruteCount(image, level, 6, 8, &z);
      PARC_CHECK(f->GetNumberOfNonEmptyCubes() == expected,
        "type %d level %d: %lld cubes, brute force %lld", type, level,
        static_cast<long long>(f->GetNumberOfNonEmptyCubes()), static_cast<long long>(expected));
      vtkIdTypeArray* counts = f->GetSlabCounts(2);
      PARC_CHECK(counts && counts->GetNumberOfValues() == static_cast<vtkIdType>(z.size()),
        "slab count length");
      for (vtkIdType k = 0;
           counts && k < counts->GetNumberOfValues() && k < static_cast<vtkIdType>(z.size()); ++k)
      {
        PARC_CHECK(counts->GetValue(k) == z[k], "type %d level %d slab %lld", type, level,
          static_cast<long long>(k));
      }
      PARC_CHECK(f->GetOutput()->GetNumberOfCells() == 6 * expected, "6 quads per cube");
    }
  }
}

// Changing the thresholds or the opacity function re-classifies from the cached ranges:
// voxels changed behind the filter's back (no Modified()) must not show up, and show up
// once the array is marked modified.
void TestReclassifyWithoutRereading()
{
  const int dims[3] = { 33, 33, 33 };
  const double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  auto image = MakeSphere(VTK_UNSIGNED_CHAR, dims, origin, spacing);
  vtkNew<vtkPARCCubeFilter> f;
  f->SetInputData(image);
  f->SetLevel(3);
  f->SetLowThreshold(200);
  f->SetHighThreshold(255);
  f->Update();
  PARC_CHECK(f->GetNumberOfNonEmptyCubes() == 0, "no value reaches 200 yet");

  vtkDataArray* s = image->GetPointData()->GetScalars();
  s->SetComponent(0, 0, 250); // silently, as the cache must assume nobody does
  f->SetLowThreshold(199);
  f->Update();
  PARC_CHECK(f->GetNumberOfNonEmptyCubes() == 0, "threshold change re-read the voxels");

  vtkNew<vtkPiecewiseFunction> otf;
  otf->AddPoint(0, 0);
  otf->AddPoint(10, 0);
  otf->AddPoint(11, 0.8);
  f->SetOpacityFunction(otf);
  f->UseOpacityFunctionOn();
  f->Update();
  const vtkIdType withOtf = f->GetNumberOfNonEmptyCubes();
  // Support (10, inf): a cube is visible iff its max exceeds 10 (the corner cube holding the
  // silent 250 is visible either way, so the brute force over current voxels agrees).
  const vtkIdType expectedOtf = BruteCount(image, 3, std::nextafter(10.0, 11.0), 1e9, nullptr);
  PARC_CHECK(withOtf == expectedOtf, "opacity classification %lld, expected %lld",
    static_cast<long long>(withOtf), static_cast<long long>(expectedOtf));
  otf->AddPoint(11, 0.0); // edit the function alone: the filter must notice (MTime)
  otf->AddPoint(200, 0.0);
  otf->AddPoint(240, 1.0);
  f->Update();
  PARC_CHECK(f->GetNumberOfNonEmptyCubes() == 0, "function edit not seen, or voxels re-read: %lld",
    static_cast<long long>(f->GetNumberOfNonEmptyCubes()));

  s->Modified();
  f->Update();
  PARC_CHECK(f->GetNumberOfNonEmptyCubes() == 1, "modified voxels not re-read: %lld",
    static_cast<long long>(f->GetNumberOfNonEmptyCubes()));
}

// Pieces: each owns whole cube slabs; their counts add up to the whole.
void TestPieces()
{
  const int dims[3] = { 40, 30, 50 };
  const double origin[3] = { -3, 2, 7 }, spacing[3] = { 0.5, 1.5, 2 };
  auto image = MakeSphere(VTK_FLOAT, dims, origin, spacing);
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(image);
  vtkNew<vtkPARCCubeFilter> whole;
  whole->SetInputConnection(producer->GetOutputPort());
  whole->SetLevel(4);
  whole->SetLowThreshold(10);
  whole->SetHighThreshold(14);
  whole->Update();
  const vtkIdType total = whole->GetNumberOfNonEmptyCubes();
  PARC_CHECK(total > 0, "shell cubes");
  for (int pieces : { 2, 3, 7, 40 })
  {
    vtkIdType sum = 0;
    std::vector<vtkIdType> slabSum(whole->GetSlabCounts(0)->GetNumberOfValues(), 0);
    for (int p = 0; p < pieces; ++p)
    {
      vtkNew<vtkPARCCubeFilter> f;
      f->SetInputConnection(producer->GetOutputPort());
      f->SetLevel(4);
      f->SetLowThreshold(10);
      f->SetHighThreshold(14);
      f->UpdatePiece(p, pieces, 0);
      sum += f->GetNumberOfNonEmptyCubes();
      for (std::size_t i = 0; i < slabSum.size(); ++i)
      {
        slabSum[i] += f->GetSlabCounts(0)->GetValue(static_cast<vtkIdType>(i));
      }
    }
    PARC_CHECK(sum == total, "%d pieces: %lld cubes, whole %lld", pieces,
      static_cast<long long>(sum), static_cast<long long>(total));
    for (std::size_t i = 0; i < slabSum.size(); ++i)
    {
      PARC_CHECK(slabSum[i] == whole->GetSlabCounts(0)->GetValue(static_cast<vtkIdType>(i)),
        "x slab %zu", i);
    }
  }

  // World coordinates: the output bounds are the non-empty cubes' bounds, inside the image.
  double b[6], ib[6];
  whole->GetOutput()->GetBounds(b);
  image->GetBounds(ib);
  PARC_CHECK(b[0] >= ib[0] && b[1] <= ib[1] && b[2] >= ib[2] && b[3] <= ib[3] && b[4] >= ib[4] &&
      b[5] <= ib[5],
    "cube bounds [%g %g %g %g %g %g] outside image", b[0], b[1], b[2], b[3], b[4], b[5]);
  // Field data the balancer reads.
  vtkFieldData* fd = whole->GetOutput()->GetFieldData();
  PARC_CHECK(fd->GetArray("WholeExtent") && fd->GetArray("CubeSize") &&
      fd->GetArray("CubeDimensions") && fd->GetArray("SlabCountsX") &&
      fd->GetArray("SlabCountsY") && fd->GetArray("SlabCountsZ"),
    "field data");
  PARC_CHECK(whole->GetOutput()->GetCellData()->GetArray("CubeIndex") != nullptr, "CubeIndex");
  vtkImageData* ranges = whole->GetCubeRangeImage();
  int cd[3];
  whole->GetCubeDimensions(cd);
  PARC_CHECK(ranges && ranges->GetNumberOfPoints() == cd[0] * cd[1] * cd[2] &&
      ranges->GetPointData()->GetArray("CubeMinimum") &&
      ranges->GetPointData()->GetArray("CubeMaximum"),
    "cube range image");
}

// One isolated cube: a closed box of 6 outward quads; two neighbours share no boundary face.
void TestGeometry()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(5, 3, 3);
  image->SetSpacing(2, 1, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  image->GetPointData()->GetScalars()->Fill(0);
  vtkNew<vtkPARCCubeFilter> f;
  f->SetInputData(image);
  f->SetCubeSize(2, 2, 2); // 2 x 1 x 1 cubes
  f->SetLowThreshold(1);
  f->SetHighThreshold(255);
  image->GetPointData()->GetScalars()->SetComponent(0, 0, 9); // corner sample of cube 0 only
  image->Modified();
  f->Update();
  PARC_CHECK(
    f->GetNumberOfNonEmptyCubes() == 1 && f->GetOutput()->GetNumberOfCells() == 6, "one box");
  double b[6];
  f->GetOutput()->GetBounds(b);
  PARC_CHECK(
    b[0] == 0 && b[1] == 4 && b[2] == 0 && b[3] == 2 && b[4] == 0 && b[5] == 2, "box bounds");
  // Outward normals: each quad's normal points away from the box centre.
  vtkPolyData* out = f->GetOutput();
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    out->GetCellPoints(c, npts, pts);
    double p0[3], p1[3], p2[3];
    out->GetPoint(pts[0], p0);
    out->GetPoint(pts[1], p1);
    out->GetPoint(pts[2], p2);
    double u[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
    double v[3] = { p2[0] - p1[0], p2[1] - p1[1], p2[2] - p1[2] };
    double n[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
      u[0] * v[1] - u[1] * v[0] };
    double d[3] = { p0[0] - 2, p0[1] - 1, p0[2] - 1 };
    PARC_CHECK(n[0] * d[0] + n[1] * d[1] + n[2] * d[2] > 0, "quad %lld faces inward",
      static_cast<long long>(c));
  }
  // The shared sample x = 2 puts a value in both cubes; boundary faces drop the shared pair.
  image->GetPointData()->GetScalars()->SetComponent(2, 0, 9);
  image->Modified();
  f->BoundaryFacesOnlyOn();
  f->Update();
  PARC_CHECK(f->GetNumberOfNonEmptyCubes() == 2 && f->GetOutput()->GetNumberOfCells() == 10,
    "two boxes: %lld cubes, %lld boundary faces",
    static_cast<long long>(f->GetNumberOfNonEmptyCubes()),
    static_cast<long long>(f->GetOutput()->GetNumberOfCells()));
}

void TestBadInput()
{
  vtkNew<vtkTest::ErrorObserver> errors;
  auto expectError = [&](vtkPARCCubeFilter* f, const char* what)
  {
    errors->Clear();
    f->AddObserver(vtkCommand::ErrorEvent, errors);
    f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    f->Update();
    PARC_CHECK(errors->GetError(), "no error for %s", what);
    PARC_CHECK(f->GetOutput()->GetNumberOfCells() == 0, "output for %s", what);
    if (errors->GetError())
    {
      // Print the message line only: ctest treats a line starting "ERROR: " as a failure.
      const std::string msg = errors->GetErrorMessage();
      const std::size_t eol = msg.find('\n');
      std::printf("expected error for %s: %s\n", what,
        msg.substr(eol == std::string::npos ? 0 : eol + 1, msg.find('\n', eol + 1) - eol - 1)
          .c_str());
    }
  };
  {
    vtkNew<vtkImageData> noScalars;
    noScalars->SetDimensions(4, 4, 4);
    vtkNew<vtkPARCCubeFilter> f;
    f->SetInputData(noScalars);
    expectError(f, "no scalars");
  }
  {
    vtkNew<vtkImageData> rgb;
    rgb->SetDimensions(4, 4, 4);
    rgb->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    vtkNew<vtkPARCCubeFilter> f;
    f->SetInputData(rgb);
    expectError(f, "3 components");
  }
  {
    vtkNew<vtkImageData> flat;
    flat->SetDimensions(4, 4, 4);
    flat->SetSpacing(1, 0, 1);
    flat->AllocateScalars(VTK_FLOAT, 1);
    vtkNew<vtkPARCCubeFilter> f;
    f->SetInputData(flat);
    expectError(f, "zero spacing");
  }
  {
    vtkNew<vtkImageData> ok;
    ok->SetDimensions(4, 4, 4);
    ok->AllocateScalars(VTK_FLOAT, 1);
    vtkNew<vtkPARCCubeFilter> f;
    f->SetInputData(ok);
    f->UseOpacityFunctionOn();
    expectError(f, "no opacity function");
    f->UseOpacityFunctionOff();
    f->SetCubeSize(2, 0, 2);
    expectError(f, "partial cube size");
  }
  {
    // NaN thresholds: an error naming them, not zero cubes without a word.
    vtkNew<vtkImageData> ok;
    ok->SetDimensions(4, 4, 4);
    ok->AllocateScalars(VTK_FLOAT, 1);
    ok->GetPointData()->GetScalars()->Fill(1);
    vtkNew<vtkPARCCubeFilter> f;
    f->SetInputData(ok);
    for (int which = 0; which < 2; ++which)
    {
      f->SetLowThreshold(which == 0 ? std::nan("") : 0.0);
      f->SetHighThreshold(which == 1 ? std::nan("") : 2.0);
      expectError(f, which == 0 ? "NaN low threshold" : "NaN high threshold");
      PARC_CHECK(errors->GetErrorMessage().find("NaN") != std::string::npos,
        "the error for a NaN threshold does not say NaN: %s", errors->GetErrorMessage().c_str());
    }
  }
  {
    vtkNew<vtkImageData> empty;
    vtkNew<vtkPARCCubeFilter> f;
    f->SetInputData(empty);
    expectError(f, "empty extent");
  }
  {
    vtkNew<vtkPARCCubeFilter> f;
    errors->Clear();
    f->AddObserver(vtkCommand::ErrorEvent, errors);
    f->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    f->Update();
    PARC_CHECK(errors->GetError(), "no error without input");
  }
}
} // anonymous namespace

int TestPARCCubeFilter(int, char*[])
{
  TestAllTypes();
  TestReclassifyWithoutRereading();
  TestPieces();
  TestGeometry();
  TestBadInput();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
