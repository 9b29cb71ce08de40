// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// vtkSlabBalancer as a VTK algorithm: costs from an array or from vtkPARCCubeFilter, the
// output table, extents with the interpolation overlap, edge cases and bad input.
#include "PARCTestCheck.h"
#include "vtkPARCCubeFilter.h"
#include "vtkSlabBalancer.h"

#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRTAnalyticSource.h"
#include "vtkTable.h"
#include "vtkTestErrorObserver.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace
{

void TestArrayCosts()
{
  vtkNew<vtkDoubleArray> costs;
  for (double c : { 0.0, 0.0, 5.0, 9.0, 12.0, 9.0, 5.0, 1.0, 0.0, 0.0 })
  {
    costs->InsertNextValue(c);
  }
  vtkNew<vtkSlabBalancer> b;
  b->SetSlabCosts(costs);
  b->SetNumberOfPieces(3);
  b->SetSlabWidth(4);
  b->SetWholeExtent(0, 39, 0, 19, -5, 30);
  b->SetSlabAxis(0);

  b->SetMethodToNaive();
  b->Update();
  const double naiveMax = b->GetMaximumPieceCost();
  int r[2];
  b->GetPieceSlabRange(0, r);
  PARC_CHECK(r[0] == 0 && r[1] == 3, "naive piece 0 [%d, %d)", r[0], r[1]);

  b->SetMethodToMinMax();
  b->Update();
  PARC_CHECK(b->GetMaximumPieceCost() == 15 && naiveMax == 30, "MinMax max %g naive %g",
    b->GetMaximumPieceCost(), naiveMax);
  PARC_CHECK(
    std::fabs(b->GetImbalance() - 15 / (41.0 / 3)) < 1e-12, "imbalance %g", b->GetImbalance());
  // Extent along x: slabs [a, b) of width 4 -> samples [4a, 4b], shared with the next piece.
  int e0[6], e1[6];
  b->GetPieceExtent(0, e0);
  b->GetPieceExtent(1, e1);
  PARC_CHECK(
    e0[1] == e1[0] && e0[0] == 0 && e0[2] == 0 && e0[3] == 19 && e0[4] == -5 && e0[5] == 30,
    "extent overlap: [%d %d] then [%d %d]", e0[0], e0[1], e1[0], e1[1]);
  int e2[6];
  b->GetPieceExtent(2, e2);
  PARC_CHECK(e2[1] == 39, "last piece ends at the whole extent: %d", e2[1]);

  vtkTable* t = b->GetOutput();
  PARC_CHECK(t->GetNumberOfRows() == 3 && t->GetColumnByName("Cost") &&
      t->GetColumnByName("Extent") && t->GetColumnByName("FirstSlab") &&
      t->GetColumnByName("EndSlab"),
    "table");
  double sum = 0;
  for (int p = 0; p < 3; ++p)
  {
    sum += t->GetValueByName(p, "Cost").ToDouble();
  }
  PARC_CHECK(sum == 41, "table costs add up: %g", sum);

  const double minMaxSquares = b->GetSquaredDeviation();
  b->SetMethodToMinSquaredDeviation();
  b->Update();
  PARC_CHECK(b->GetSquaredDeviation() <= minMaxSquares, "MinSq %g worse than MinMax %g on squares",
    b->GetSquaredDeviation(), minMaxSquares);

  // More pieces than slabs: every piece valid, extra ones empty (empty extent along x).
  b->SetNumberOfPieces(13);
  b->SetMethodToMinMax();
  b->Update();
  int empties = 0;
  for (int p = 0; p < 13; ++p)
  {
    int e[6];
    b->GetPieceExtent(p, e);
    empties += e[0] > e[1];
  }
  PARC_CHECK(b->GetMaximumPieceCost() == 12 && empties >= 3, "P > n: max %g, %d empty",
    b->GetMaximumPieceCost(), empties);

  // Any numeric array type.
  vtkNew<vtkFloatArray> fc;
  fc->InsertNextValue(1.5f);
  fc->InsertNextValue(2.5f);
  b->SetSlabCosts(fc);
  b->SetNumberOfPieces(2);
  b->Update();
  PARC_CHECK(b->GetMaximumPieceCost() == 2.5, "float costs");
}

void TestFromCubeFilter()
{
  vtkNew<vtkRTAnalyticSource> src;
  src->SetWholeExtent(-32, 31, -32, 31, -32, 31);
  vtkNew<vtkPARCCubeFilter> cubes;
  cubes->SetInputConnection(src->GetOutputPort());
  cubes->SetLevel(4);
  cubes->SetLowThreshold(200);
  cubes->SetHighThreshold(1000);
  vtkNew<vtkSlabBalancer> b;
  b->SetInputConnection(cubes->GetOutputPort());
  b->SetNumberOfPieces(4);
  b->SetMethodToNaive();
  b->Update();
  const double naive = b->GetImbalance();
  b->SetMethodToMinMax();
  b->Update();
  const double balanced = b->GetImbalance();
  std::printf("RTAnalytic level 4, 4 pieces: naive imbalance %.3f, MinMax %.3f\n", naive, balanced);
  PARC_CHECK(balanced <= naive && balanced < 1.2, "balanced %g naive %g", balanced, naive);
  PARC_CHECK(b->GetTotalCost() == cubes->GetNumberOfNonEmptyCubes(), "costs are the cube counts");
  // Extents cover the whole extent, in order, each sharing its last sample with the next.
  int prev[6];
  for (int p = 0; p < 4; ++p)
  {
    int e[6];
    b->GetPieceExtent(p, e);
    PARC_CHECK(e[0] == -32 && e[1] == 31 && e[2] == -32 && e[3] == 31, "piece %d across", p);
    PARC_CHECK(p > 0 || e[4] == -32, "first piece starts at the whole extent");
    PARC_CHECK(p < 3 || e[5] == 31, "last piece ends at the whole extent");
    PARC_CHECK(
      p == 0 || e[4] == prev[5], "piece %d starts at %d, previous ended at %d", p, e[4], prev[5]);
    std::copy(e, e + 6, prev);
  }
}

void TestBadInput()
{
  vtkNew<vtkTest::ErrorObserver> errors;
  auto expectError = [&](vtkSlabBalancer* b, const char* what, const char* names = nullptr)
  {
    errors->Clear();
    b->AddObserver(vtkCommand::ErrorEvent, errors);
    b->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    b->Update();
    PARC_CHECK(errors->GetError(), "no error for %s", what);
    PARC_CHECK(b->GetOutput()->GetNumberOfRows() == 0 && b->GetMaximumPieceCost() == 0,
      "output for %s", what);
    if (errors->GetError())
    {
      // Print the message line only: ctest treats a line starting "ERROR: " as a failure.
      const std::string msg = errors->GetErrorMessage();
      PARC_CHECK(!names || msg.find(names) != std::string::npos,
        "the error for %s does not say '%s': %s", what, names, msg.c_str());
      const std::size_t eol = msg.find('\n');
      std::printf("expected error for %s: %s\n", what,
        msg.substr(eol == std::string::npos ? 0 : eol + 1, msg.find('\n', eol + 1) - eol - 1)
          .c_str());
    }
  };
  vtkNew<vtkSlabBalancer> b;
  expectError(b, "no costs");
  vtkNew<vtkDoubleArray> costs;
  costs->InsertNextValue(1);
  costs->InsertNextValue(-1);
  b->SetSlabCosts(costs);
  expectError(b, "negative cost");
  costs->SetValue(1, NAN);
  costs->Modified();
  expectError(b, "NaN cost");
  costs->SetValue(1, 1);
  costs->Modified();
  b->SetNumberOfPieces(0);
  expectError(b, "zero pieces");
  b->SetNumberOfPieces(2);
  vtkNew<vtkDoubleArray> two;
  two->SetNumberOfComponents(2);
  two->InsertNextTuple2(1, 2);
  b->SetSlabCosts(two);
  expectError(b, "two-component costs");
  // An empty cost array is no costs at all, not four zero-cost pieces.
  vtkNew<vtkDoubleArray> none;
  b->SetSlabCosts(none);
  b->SetNumberOfPieces(4);
  expectError(b, "empty cost array", "empty");
  // Finite costs whose total overflows: an error, not inf/NaN piece costs.
  vtkNew<vtkDoubleArray> huge;
  for (int i = 0; i < 4; ++i)
  {
    huge->InsertNextValue(1e308);
  }
  b->SetSlabCosts(huge);
  expectError(b, "costs of 1e308", "not finite");
  b->SetMethodToMinSquaredDeviation();
  expectError(b, "costs of 1e308, squared deviation", "not finite");
  // Large but finite totals balance exactly, also where squared deviations would overflow.
  vtkNew<vtkDoubleArray> large;
  for (double c : { 1e300, 1e300, 1e300, 3e300 })
  {
    large->InsertNextValue(c);
  }
  b->SetSlabCosts(large);
  b->SetNumberOfPieces(2);
  errors->Clear();
  b->Update();
  int range[2] = { -1, -1 };
  b->GetPieceSlabRange(1, range);
  PARC_CHECK(
    !errors->GetError() && range[0] == 3 && range[1] == 4 && b->GetMaximumPieceCost() == 3e300,
    "1e300 costs, squared deviation: piece 1 slabs [%d, %d), max %g", range[0], range[1],
    b->GetMaximumPieceCost());
  b->SetMethodToMinMax();
  vtkNew<vtkSlabBalancer> wrongInput;
  vtkNew<vtkRTAnalyticSource> src;
  wrongInput->SetInputConnection(src->GetOutputPort());
  expectError(wrongInput, "input without slab counts");
}
} // anonymous namespace

int TestSlabBalancer(int, char*[])
{
  TestArrayCosts();
  TestFromCubeFilter();
  TestBadInput();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
