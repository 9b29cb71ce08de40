// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The classification tables equal the functions they come from (issue "Fast on any scene").
//  1. Seeded random transfer functions (2-10 nodes inside, outside and on the scalar range and
//     exactly on table entries, steep ramps, duplicate scalars, clamping on and off, midpoint
//     and sharpness, RGB, HSV, Lab and diverging colour, now and then discretized
//     (vtkDiscretizableColorTransferFunction) or on a log scale) over uint8, uint16, int16, float
//     and double ranges: every entry of BuildTables' opacity, colour and gray tables and of
//     BuildGradientOpacityTable's table equals GetValue / GetColor at the entry's scalar (the
//     scalar the lookup maps to it) within 1e-6, and OpacitySupport::FromTable of the opacity
//     table holds an entry's scalar iff GetValue there is > 0 (skipping stays exact).
//     VTK 9.2's GetTable fails this: a colour entry exactly on the first node is black.
//  2. The table build time for 65536 entries (printed, with GetTable's for comparison).
//  3. Neghip with colour nodes at 10, 105, 200 (not spanning the data) against the reference
//     integrator: at the level of the same colours with end nodes at 0 and 255 (RMSE <= 1/255),
//     and the two fast images agree (the functions are equal on [0, 255]).
// PARC_TABLES_SEED=N (environment) changes the seed of part 1.
#include "PARCTestCheck.h"
#include "PARCTestScenes.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkDiscretizableColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCSceneBridge.h"
#include "vtkSmartPointer.h"
#include "vtkVariant.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace
{
using Rng = std::mt19937_64;

double Uniform(Rng& rng, double a, double b)
{
  return std::uniform_real_distribution<double>(a, b)(rng);
}

int Pick(Rng& rng, int n)
{
  return static_cast<int>(rng() % static_cast<unsigned>(n));
}

// A node position on [lo, hi] sampled at lo + i dx: inside, outside, on an end, exactly on an
// entry, or a steep step after `previous`.
double NodeX(Rng& rng, double lo, double hi, double dx, int entries, double previous)
{
  const double r = hi - lo;
  switch (Pick(rng, 7))
  {
    case 0:
      return Uniform(rng, lo - 0.3 * r, hi + 0.3 * r);
    case 1:
    case 2:
      return lo + Pick(rng, entries) * dx; // exactly on an entry
    case 3:
      return Pick(rng, 2) ? lo : lo + (entries - 1) * dx;
    case 4:
      return Pick(rng, 2) ? lo - Uniform(rng, 0, 2 * r) : hi + Uniform(rng, 0, 2 * r);
    case 5:
      return previous + r * std::pow(10.0, -Uniform(rng, 3, 9)); // steep ramp
    default:
      return Uniform(rng, lo, hi);
  }
}

void Shape(Rng& rng, double& midpoint, double& sharpness)
{
  static const double specialMid[] = { 0, 0.5, 1, 0.5 };
  static const double specialSharp[] = { 0, 0.005, 0.995, 1, 0.5 };
  midpoint = Pick(rng, 3) ? Uniform(rng, 0, 1) : specialMid[Pick(rng, 4)];
  sharpness = Pick(rng, 3) ? Uniform(rng, 0, 1) : specialSharp[Pick(rng, 5)];
  if (Pick(rng, 3) == 0)
  {
    midpoint = 0.5;
    sharpness = 0;
  }
}

vtkSmartPointer<vtkPiecewiseFunction> RandomFunction(
  Rng& rng, double lo, double hi, double dx, int entries)
{
  auto f = vtkSmartPointer<vtkPiecewiseFunction>::New();
  f->SetUseLogScale(Pick(rng, 12) == 0);
  f->SetAllowDuplicateScalars(Pick(rng, 4) == 0);
  f->SetClamping(Pick(rng, 2));
  const int n = 2 + Pick(rng, 9);
  double x = lo;
  for (int k = 0; k < n; ++k)
  {
    x = (k > 0 && f->GetAllowDuplicateScalars() && Pick(rng, 5) == 0)
      ? x
      : NodeX(rng, lo, hi, dx, entries, x);
    double midpoint, sharpness;
    Shape(rng, midpoint, sharpness);
    const double y = Pick(rng, 4) == 0 ? 0.0 : Uniform(rng, 0, 1);
    f->AddPoint(x, y, midpoint, sharpness);
  }
  return f;
}

vtkSmartPointer<vtkColorTransferFunction> RandomColor(
  Rng& rng, double lo, double hi, double dx, int entries)
{
  // Now and then a discretized or log-scale function (evaluated per entry, not by segments).
  const bool discretize = Pick(rng, 10) == 0;
  vtkSmartPointer<vtkColorTransferFunction> f;
  if (discretize)
  {
    f = vtkSmartPointer<vtkDiscretizableColorTransferFunction>::New();
  }
  else
  {
    f = vtkSmartPointer<vtkColorTransferFunction>::New();
  }
  if (Pick(rng, 12) == 0)
  {
    f->SetScaleToLog10();
  }
  f->SetAllowDuplicateScalars(Pick(rng, 4) == 0);
  f->SetClamping(Pick(rng, 2));
  switch (Pick(rng, 6))
  {
    case 0:
    case 1:
      f->SetColorSpaceToHSV();
      f->SetHSVWrap(Pick(rng, 2));
      break;
    case 2:
      f->SetColorSpaceToLab();
      break;
    case 3:
      f->SetColorSpaceToDiverging();
      break;
    default:
      f->SetColorSpaceToRGB();
  }
  const int n = 2 + Pick(rng, 9);
  double x = lo;
  for (int k = 0; k < n; ++k)
  {
    x = (k > 0 && f->GetAllowDuplicateScalars() && Pick(rng, 5) == 0)
      ? x
      : NodeX(rng, lo, hi, dx, entries, x);
    double midpoint, sharpness;
    Shape(rng, midpoint, sharpness);
    f->AddRGBPoint(
      x, Uniform(rng, 0, 1), Uniform(rng, 0, 1), Uniform(rng, 0, 1), midpoint, sharpness);
  }
  if (discretize)
  {
    auto* d = vtkDiscretizableColorTransferFunction::SafeDownCast(f);
    d->DiscretizeOn();
    d->SetNumberOfValues(2 + Pick(rng, 30));
    d->Build();
  }
  return f;
}

// Within 1e-6, or both NaN (a log scale over nodes <= 0 gives NaN, in the function and the table).
bool Same(double a, double b)
{
  return std::fabs(a - b) <= 1e-6 || (std::isnan(a) && std::isnan(b));
}

double Clamp01(double v)
{
  return std::min(1.0, std::max(0.0, v));
}

struct DataRange
{
  int Type;
  double Min, Max;
  int Trials;
};

// Part 1 for one data type and range; returns the number of bad entries.
int CheckTables(const DataRange& data, Rng& rng)
{
  auto scalars = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(data.Type));
  scalars->SetNumberOfTuples(1);
  int bad = 0, checked = 0, printed = 0;
  std::map<std::string, int> byTable;
  for (int trial = 0; trial < data.Trials; ++trial)
  {
    // The table's own layout first (BuildTables picks it from the type and range).
    vtkNew<vtkPiecewiseFunction> probe;
    probe->AddPoint(0, 0);
    vtkNew<vtkColorTransferFunction> probeColor;
    probeColor->AddRGBPoint(0, 0, 0, 0);
    vtkparc::Scene scene;
    scene.Scalars = scalars;
    scene.Opacity = probe;
    scene.Color = probeColor;
    vtkparc::ClassificationTables t;
    vtkparc::BuildTables(scene, data.Min, data.Max, t);
    const double dx = (t.ScalarMax - t.ScalarMin) / (t.Size - 1);

    auto opacity = RandomFunction(rng, t.ScalarMin, t.ScalarMax, dx, t.Size);
    auto color = RandomColor(rng, t.ScalarMin, t.ScalarMax, dx, t.Size);
    auto gray = RandomFunction(rng, t.ScalarMin, t.ScalarMax, dx, t.Size);
    const double gradientMax = Uniform(rng, 0.5, 300);
    const double gdx = gradientMax / 1023;
    auto gradient = RandomFunction(rng, 0, gradientMax, gdx, 1024);
    const bool useGray = Pick(rng, 4) == 0;
    scene.Opacity = opacity;
    scene.Color = useGray ? nullptr : color.Get();
    scene.Gray = useGray ? gray.Get() : nullptr;
    scene.GradientOpacity = gradient;
    vtkparc::BuildTables(scene, data.Min, data.Max, t);
    vtkparc::BuildGradientOpacityTable(scene, gradientMax, t);
    const auto support =
      vtkparc::OpacitySupport::FromTable(t.Opacity.data(), t.Size, t.ScalarMin, dx);

    auto report = [&](const char* table, int i, double x, double got, double want)
    {
      ++bad;
      ++byTable[table];
      if (printed++ < 12)
      {
        std::printf("  type %d [%g, %g] trial %d: %s entry %d (x = %.17g) is %.9g, the "
                    "function gives %.9g\n",
          data.Type, data.Min, data.Max, trial, table, i, x, got, want);
      }
    };
    for (int i = 0; i < t.Size; ++i)
    {
      const double x = t.ScalarMin + i * dx;
      const double a = opacity->GetValue(x);
      ++checked;
      if (!Same(t.Opacity[i], a))
      {
        report("opacity", i, x, t.Opacity[i], a);
      }
      if (a > 1e-30 || a == 0)
      {
        if (support.Contains(x) != (a > 0))
        {
          report("opacity support", i, x, support.Contains(x), a);
        }
      }
      double c[3];
      if (useGray)
      {
        c[0] = c[1] = c[2] = gray->GetValue(x);
      }
      else
      {
        color->GetColor(x, c);
      }
      for (int k = 0; k < 3; ++k)
      {
        if (!Same(t.Color[3 * i + k], Clamp01(c[k])))
        {
          report(useGray ? "gray" : "colour", i, x, t.Color[3 * i + k], Clamp01(c[k]));
          break;
        }
      }
    }
    PARC_CHECK(t.GradientOpacity.size() == 1024 && t.GradientMax == gradientMax,
      "gradient table of %zu entries over [0, %g]", t.GradientOpacity.size(), t.GradientMax);
    for (int j = 0; j < static_cast<int>(t.GradientOpacity.size()); ++j)
    {
      const double m = j * gdx;
      const double g = gradient->GetValue(m);
      if (!Same(t.GradientOpacity[j], g))
      {
        report("gradient opacity", j, m, t.GradientOpacity[j], g);
      }
    }
  }
  std::string tables;
  for (const auto& b : byTable)
  {
    tables += (tables.empty() ? " (" : ", ") + b.first + " " + std::to_string(b.second);
  }
  std::printf("type %d over [%g, %g]: %d functions, %d entries checked, %d wrong%s\n", data.Type,
    data.Min, data.Max, data.Trials, checked, bad, tables.empty() ? "" : (tables + ")").c_str());
  return bad;
}

void TestTables()
{
  const char* seedText = std::getenv("PARC_TABLES_SEED");
  Rng rng(seedText ? std::strtoull(seedText, nullptr, 10) : 20240611);
  const DataRange ranges[] = {
    { VTK_UNSIGNED_CHAR, 0, 255, 400 },
    { VTK_UNSIGNED_CHAR, 3, 200, 100 },
    { VTK_UNSIGNED_SHORT, 0, 65535, 12 },
    { VTK_UNSIGNED_SHORT, 100, 4095, 60 },
    { VTK_SHORT, -1024, 3071, 60 },
    { VTK_SHORT, -32768, 32767, 8 },
    { VTK_FLOAT, -1.5, 2.7, 60 },
    { VTK_FLOAT, 0, 1000, 40 },
    { VTK_DOUBLE, -3e-4, 7e-4, 40 },
  };
  int bad = 0;
  for (const DataRange& r : ranges)
  {
    bad += CheckTables(r, rng);
  }
  PARC_CHECK(bad == 0, "%d table entries differ from their function", bad);

  // The user's case: nodes 10, 105, 200 on 8-bit data, entry 10 on the first node.
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(10, 1, 0.5, 0.2);
  color->AddRGBPoint(105, 0.2, 1, 0.3);
  color->AddRGBPoint(200, 0.1, 0.2, 1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(10, 0.5);
  auto scalars =
    vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(VTK_UNSIGNED_CHAR));
  vtkparc::Scene scene;
  scene.Scalars = scalars;
  scene.Opacity = opacity;
  scene.Color = color;
  vtkparc::ClassificationTables t;
  vtkparc::BuildTables(scene, 0, 255, t);
  PARC_CHECK(t.Size == 256 && t.Color[30] == 1 && t.Color[31] == 0.5f && t.Color[32] == 0.2f,
    "entry 10 (the first node) is (%g, %g, %g), not (1, 0.5, 0.2)", t.Color[30], t.Color[31],
    t.Color[32]);
}

double Milliseconds(
  std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Part 2: build time of 65536-entry tables (uint16 over [0, 65535]), best of five.
void TimeTables()
{
  auto scalars =
    vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(VTK_UNSIGNED_SHORT));
  for (int n : { 4, 16, 64, 256 })
  {
    vtkNew<vtkColorTransferFunction> color;
    vtkNew<vtkPiecewiseFunction> opacity;
    for (int k = 0; k < n; ++k)
    {
      const double x = 1000 + k * 60000.0 / (n - 1);
      color->AddRGBPoint(x, k % 2, 0.5, 1 - 0.5 * (k % 2));
      opacity->AddPoint(x, 0.2 + 0.1 * (k % 3));
    }
    vtkparc::Scene scene;
    scene.Scalars = scalars;
    scene.Opacity = opacity;
    scene.Color = color;
    vtkparc::ClassificationTables t;
    double best = HUGE_VAL, bestGetTable = HUGE_VAL;
    std::vector<float> a(65536), c(3 * 65536);
    for (int r = 0; r < 5; ++r)
    {
      const auto t0 = std::chrono::steady_clock::now();
      vtkparc::BuildTables(scene, 0, 65535, t);
      const auto t1 = std::chrono::steady_clock::now();
      opacity->GetTable(0, 65535, 65536, a.data());
      color->GetTable(0, 65535, 65536, c.data());
      const auto t2 = std::chrono::steady_clock::now();
      best = std::min(best, Milliseconds(t0, t1));
      bestGetTable = std::min(bestGetTable, Milliseconds(t1, t2));
    }
    std::printf("BuildTables, 65536 entries, %d nodes: %.2f ms (VTK's GetTable for opacity and "
                "colour: %.2f ms)\n",
      n, best, bestGetTable);
  }
}

using Image = std::vector<float>;

Image RenderNeghip(vtkImageData* image, vtkVolumeProperty* property, bool reference)
{
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(image);
  mapper->SetController(nullptr);
  mapper->SetUseReferenceIntegrator(reference);
  mapper->SetReferenceStep(1.0 / 8);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> rw;
  rw->SetOffScreenRendering(1);
  rw->SetMultiSamples(0);
  rw->SetSize(96, 96);
  rw->AddRenderer(ren);
  vtkCamera* camera = ren->GetActiveCamera();
  camera->SetFocalPoint(31.5, 31.5, 31.5);
  camera->SetPosition(31.5 + 90, 31.5 - 110, 31.5 + 60);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(40);
  ren->ResetCameraClippingRange();
  rw->Render();
  vtkImageData* last = mapper->GetLastImage();
  vtkDataArray* rgba = last ? last->GetPointData()->GetArray("RGBA") : nullptr;
  Image out(4 * static_cast<std::size_t>(rgba ? rgba->GetNumberOfTuples() : 0));
  for (std::size_t k = 0; k < out.size(); ++k)
  {
    out[k] = static_cast<float>(rgba->GetComponent(k / 4, k % 4));
  }
  return out;
}

void Compare(const Image& a, const Image& b, double& rmse, double& max)
{
  rmse = max = HUGE_VAL;
  if (a.size() != b.size() || a.empty())
  {
    return;
  }
  double se = 0;
  max = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    const double d = static_cast<double>(a[k]) - b[k];
    se += d * d;
    max = std::max(max, std::fabs(d));
  }
  rmse = std::sqrt(se / a.size());
}

// Part 3: colour nodes at 10, 105, 200 against the same colours with end nodes at 0 and 255.
void TestImage()
{
  vtkSmartPointer<vtkImageData> neghip = parctest::ReadNeghip();
  const double c10[3] = { 0.9, 0.3, 0.1 }, c105[3] = { 1, 0.9, 0.4 }, c200[3] = { 1, 1, 1 };
  double rmse[2], max[2];
  Image fast[2];
  for (int variant = 0; variant < 2; ++variant)
  {
    vtkNew<vtkColorTransferFunction> color;
    if (variant == 1)
    {
      color->AddRGBPoint(0, c10[0], c10[1], c10[2]);
      color->AddRGBPoint(255, c200[0], c200[1], c200[2]);
    }
    color->AddRGBPoint(10, c10[0], c10[1], c10[2]);
    color->AddRGBPoint(105, c105[0], c105[1], c105[2]);
    color->AddRGBPoint(200, c200[0], c200[1], c200[2]);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0, 0);
    opacity->AddPoint(6, 0);
    opacity->AddPoint(12, 0.25);
    opacity->AddPoint(255, 0.6);
    vtkNew<vtkVolumeProperty> property;
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetInterpolationTypeToLinear();
    fast[variant] = RenderNeghip(neghip, property, false);
    const Image ref = RenderNeghip(neghip, property, true);
    Compare(fast[variant], ref, rmse[variant], max[variant]);
    std::printf("neghip, colour nodes %s: fast vs reference RMSE %.3f/255, max %.1f/255\n",
      variant ? "0, 10, 105, 200, 255" : "10, 105, 200", 255 * rmse[variant], 255 * max[variant]);
  }
  double rmseFast, maxFast;
  Compare(fast[0], fast[1], rmseFast, maxFast);
  std::printf("fast images of the two variants: RMSE %.5f/255, max %.5f/255\n", 255 * rmseFast,
    255 * maxFast);
  PARC_CHECK(rmse[0] <= 1.0 / 255 && rmse[0] <= rmse[1] + 0.1 / 255,
    "nodes 10, 105, 200: RMSE %.3f/255 against %.3f/255 with end nodes", 255 * rmse[0],
    255 * rmse[1]);
  PARC_CHECK(maxFast < 1e-4, "the two variants' fast images differ by up to %g", maxFast);
}
} // anonymous namespace

// vtkparc::FiniteScalarRange against vtkDataArray::GetFiniteRange on seeded random arrays of
// every common type, with NaN and infinities salted into the floating ones, one and two
// components; an array of NaN only is left to VTK (false).
void TestFiniteRange()
{
  Rng rng(20261216);
  const int types[] = { VTK_UNSIGNED_CHAR, VTK_SIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT, VTK_INT,
    VTK_LONG_LONG, VTK_FLOAT, VTK_DOUBLE };
  int cases = 0;
  for (int t = 0; t < 48; ++t)
  {
    const int type = types[t % 8];
    const int components = 1 + t % 2;
    vtkSmartPointer<vtkDataArray> a =
      vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(type));
    a->SetNumberOfComponents(components);
    const vtkIdType n = 1 + static_cast<vtkIdType>(rng() % 5000);
    a->SetNumberOfTuples(n);
    const double lo = a->GetDataTypeMin(), hi = a->GetDataTypeMax();
    const bool floating = type == VTK_FLOAT || type == VTK_DOUBLE;
    for (vtkIdType i = 0; i < n * components; ++i)
    {
      double v = floating ? Uniform(rng, -1e6, 1e6) : std::floor(Uniform(rng, lo, hi));
      if (floating && rng() % 50 == 0)
      {
        const double odd[3] = { std::nan(""), INFINITY, -INFINITY };
        v = odd[rng() % 3];
      }
      a->SetVariantValue(i, vtkVariant(v));
    }
    for (int c = 0; c < components; ++c)
    {
      double mine[2] = { 0, 0 }, vtk[2] = { 0, 0 };
      const bool ok = vtkparc::FiniteScalarRange(a, c, mine);
      a->GetFiniteRange(vtk, c);
      PARC_CHECK(ok && mine[0] == vtk[0] && mine[1] == vtk[1],
        "finite range of %s component %d: [%.17g, %.17g], VTK [%.17g, %.17g]",
        a->GetDataTypeAsString(), c, mine[0], mine[1], vtk[0], vtk[1]);
      ++cases;
    }
  }
  vtkNew<vtkFloatArray> nan;
  nan->SetNumberOfTuples(10);
  nan->Fill(std::nan(""));
  double range[2] = { 1, 2 };
  PARC_CHECK(!vtkparc::FiniteScalarRange(nan, 0, range) && range[0] == 1 && range[1] == 2,
    "an array of NaN only has no finite range");
  PARC_CHECK(!vtkparc::FiniteScalarRange(nan, 1, range), "a component that is not there");
  std::printf("finite range: %d arrays equal to VTK's\n", cases);
}

int TestPARCTransferTables(int, char*[])
{
  TestFiniteRange();
  TestTables();
  TimeTables();
  TestImage();
  if (parctest::Failures())
  {
    std::printf("%d failure(s)\n", parctest::Failures());
    return EXIT_FAILURE;
  }
  std::printf("transfer function tables: OK\n");
  return EXIT_SUCCESS;
}
