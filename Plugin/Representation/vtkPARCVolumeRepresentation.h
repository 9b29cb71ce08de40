// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPARCVolumeRepresentation
 * @brief   ParaView's image volume representation with vtkParallelRayCastMapper as its mapper.
 *
 * The representation behind "PARC Ray Cast" (Plugin/PARCPlugin.xml): everything ParaView's
 * "Volume" representation of image data does (colour and opacity maps from the colour map
 * editor, shading, scalar opacity unit distance, the array to render) with PARC's mapper, plus
 * its own controls: PARC level, empty-space skipping, sample distance, early ray termination,
 * partition and compositing methods.
 *
 * How the ranks of an `mpirun pvbatch` (or pvserver) share the work is ParallelMode:
 *
 * - PARC_SLABS (the default): the mapper takes the global controller and reads its input
 *   straight from the upstream algorithm, asking it for this rank's balanced slab (plus a ghost
 *   layer when gradients are needed); it composites the ranks' images in visibility order
 *   itself, onto rank 0, whose image ParaView then composites with the other ranks' empty
 *   ones. The upstream must honour extent requests (a reader of raw, VTI, ... files, or
 *   filters that pass extents through). If it does not (its output does not hold the slab the
 *   mapper asked for, e.g. after a filter that redistributes the data), every rank stops with
 *   the mapper's error ("The input does not hold this rank's slabs") and nothing is drawn.
 *   An upstream that executes collectively (vtkMPIImageReader, ParaView's raw image reader
 *   under MPI) cannot be asked for slabs from inside a render rank by rank: then the
 *   representation warns once and renders as PARAVIEW_PIECES.
 * - PARAVIEW_PIECES: each rank renders, serially, the piece ParaView delivered to it, and
 *   ParaView's ordered compositing blends the pieces in visibility order, as it does for its
 *   own volume representation. Works with any distribution of image pieces that ParaView can
 *   order (disjoint boxes); no balancing.
 *
 * With one rank both modes are the same serial render.
 *
 * Bad input gets an error naming the problem, and nothing is drawn: an input that is not
 * vtkImageData (checked here), cell scalars, several components, no scalars (the mapper's
 * checks).
 */
#ifndef vtkPARCVolumeRepresentation_h
#define vtkPARCVolumeRepresentation_h

#include "vtkImageVolumeRepresentation.h"
#include "vtkPARCPVRenderingModule.h" // for export macro

class vtkParallelRayCastMapper;

class VTKPARCPVRENDERING_EXPORT vtkPARCVolumeRepresentation : public vtkImageVolumeRepresentation
{
public:
  static vtkPARCVolumeRepresentation* New();
  vtkTypeMacro(vtkPARCVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  enum ParallelModes
  {
    PARC_SLABS = 0,
    PARAVIEW_PIECES = 1
  };

  ///@{
  /**
   * How the ranks share the volume (see the class documentation): PARC_SLABS (default) or
   * PARAVIEW_PIECES.
   */
  void SetParallelMode(int mode);
  vtkGetMacro(ParallelMode, int);
  ///@}

  ///@{
  /// Forwarded to vtkParallelRayCastMapper (see its documentation).
  void SetPARCLevel(int level);
  void SetSkipEmptySpace(bool skip);
  void SetSampleDistance(double distance);
  void SetEarlyRayTermination(bool terminate);
  void SetPartitionMethod(int method);
  void SetCompositeMethod(int method);
  ///@}

  /// The mapper, e.g. for its last float image (GetLastImage()) and its counters.
  vtkParallelRayCastMapper* GetParallelRayCastMapper();

protected:
  vtkPARCVolumeRepresentation();
  ~vtkPARCVolumeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  /// Whether this render uses the mapper's own slabs and compositing (several ranks, PARC_SLABS).
  bool UseSlabs();

  int ParallelMode = PARC_SLABS;
  bool ValidInput = true;
  bool WarnedCollective = false;

private:
  vtkPARCVolumeRepresentation(const vtkPARCVolumeRepresentation&) = delete;
  void operator=(const vtkPARCVolumeRepresentation&) = delete;
};

#endif
