// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkSlabBalancer
 * @brief   Assigns each piece (rank) a contiguous run of slabs with balanced cost.
 *
 * Given per-slab costs c[0..n) (typically the PARC non-empty cube counts of each cube slab
 * along one axis) and a number of pieces P, computes P contiguous slab ranges:
 * - Naive: equal slab counts (the usual practice, and the baseline to beat);
 * - MinMax: the exact minimum of the largest piece cost;
 * - MinSquaredDeviation: the exact minimum of the sum of squared deviations from the mean.
 * Tie rules are deterministic and documented in vtkPARCSlabPartition.h: MinMax places each
 * cut, left to right, closest to its ideal share of the total among the optimal positions;
 * MinSquaredDeviation keeps, from the last cut backwards, the smallest optimal position.
 *
 * Costs come from the input connection (a vtkPARCCubeFilter output: its field data
 * "SlabCounts{X,Y,Z}" for SlabAxis, and "WholeExtent"/"CubeSize" to map slabs back to image
 * extents), or, with no input connected, from SetSlabCosts() with SetWholeExtent() and
 * SetSlabWidth(). The output is a vtkTable with one row per piece: "Piece", "FirstSlab",
 * "EndSlab" (one past the last), "NumberOfSlabs", "Cost", and "Extent" (6 components).
 *
 * Piece extents include the one-sample overlap a ray caster needs: slabs [a, b) of width w
 * cover samples [a w, b w] along the axis, so the last sample of one piece is the first of
 * the next and trilinear interpolation inside every cell stays local. An empty piece gets an
 * empty extent (min > max along the slab axis).
 *
 * Distributed input: when the request is in pieces (UPDATE_NUMBER_OF_PIECES > 1, as under
 * pvbatch with MPI) and the Controller has more than one process, each rank's input holds only
 * the cubes it owns, so the slab costs are summed over the ranks first; every rank then
 * computes the same partition, and only piece 0 fills the output table (the others output an
 * empty table, so a gathered table has one row per piece). Ranks that disagree on the number
 * of slabs all report an error instead of waiting on each other.
 *
 * Bad input (P < 1, a negative, NaN or infinite cost, no costs at all, a bad axis) is
 * reported with vtkErrorMacro and gives an empty table.
 *
 * @sa vtkPARCCubeFilter
 */
#ifndef vtkSlabBalancer_h
#define vtkSlabBalancer_h

#include "vtkPARCFiltersModule.h" // for export macro
#include "vtkTableAlgorithm.h"

#include <vector> // for std::vector in a private method

class vtkDataArray;
class vtkMultiProcessController;

class VTKPARCFILTERS_EXPORT vtkSlabBalancer : public vtkTableAlgorithm
{
public:
  static vtkSlabBalancer* New();
  vtkTypeMacro(vtkSlabBalancer, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PartitionMethods
  {
    NAIVE = 0,
    MIN_MAX = 1,
    MIN_SQUARED_DEVIATION = 2
  };

  ///@{
  /// Number of pieces (ranks). Default 1.
  vtkSetMacro(NumberOfPieces, int);
  vtkGetMacro(NumberOfPieces, int);
  ///@}

  ///@{
  /// Partition method. Default MIN_MAX.
  vtkSetClampMacro(Method, int, NAIVE, MIN_SQUARED_DEVIATION);
  vtkGetMacro(Method, int);
  void SetMethodToNaive() { this->SetMethod(NAIVE); }
  void SetMethodToMinMax() { this->SetMethod(MIN_MAX); }
  void SetMethodToMinSquaredDeviation() { this->SetMethod(MIN_SQUARED_DEVIATION); }
  const char* GetMethodAsString();
  ///@}

  ///@{
  /// Axis the slabs are cut along (0 = x, 1 = y, 2 = z). Default 2.
  vtkSetMacro(SlabAxis, int);
  vtkGetMacro(SlabAxis, int);
  ///@}

  ///@{
  /// Per-slab costs (one component, any numeric type), used when no input is connected.
  void SetSlabCosts(vtkDataArray* costs);
  vtkGetObjectMacro(SlabCosts, vtkDataArray);
  ///@}

  ///@{
  /**
   * With SetSlabCosts: the image extent the slabs cut. Default (0, -1, 0, -1, 0, -1), meaning
   * [0, n * SlabWidth] along SlabAxis and [0, 0] across it.
   */
  vtkSetVector6Macro(WholeExtent, int);
  vtkGetVector6Macro(WholeExtent, int);
  ///@}

  ///@{
  /// With SetSlabCosts: the cells per slab along SlabAxis. Default 1.
  vtkSetMacro(SlabWidth, int);
  vtkGetMacro(SlabWidth, int);
  ///@}

  ///@{
  /// Results of the last update (empty when it failed).
  int GetNumberOfSlabs() const;
  double GetPieceCost(int piece) const;
  void GetPieceSlabRange(int piece, int range[2]) const;
  void GetPieceExtent(int piece, int extent[6]) const;
  double GetMaximumPieceCost() const;
  double GetTotalCost() const;
  /// Largest piece cost over the mean piece cost (1 when all costs are zero).
  double GetImbalance() const;
  /// Sum over pieces of (cost - mean)^2.
  double GetSquaredDeviation() const;
  ///@}

  ///@{
  /**
   * Controller used to sum distributed slab costs. Default: the global controller.
   */
  void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  vtkMTimeType GetMTime() override;

protected:
  vtkSlabBalancer();
  ~vtkSlabBalancer() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfPieces = 1;
  int Method = MIN_MAX;
  int SlabAxis = 2;
  vtkDataArray* SlabCosts = nullptr;
  int WholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  int SlabWidth = 1;
  vtkMultiProcessController* Controller = nullptr;

private:
  vtkSlabBalancer(const vtkSlabBalancer&) = delete;
  void operator=(const vtkSlabBalancer&) = delete;

  // This rank's costs, extent and slab width, from the input or the SetSlabCosts() state.
  bool GatherCosts(vtkDataObject* input, std::vector<double>& values, int wext[6], int& width);

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
