// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCRayCaster.h
 * @brief  The PARC ray caster in plain C++: ray geometry, scan-converted ray bounds, the fast
 *         front-to-back integrator, and an independent reference integrator.
 *
 * Everything works in the volume's continuous index space (sample (i, j, k) at (i, j, k)),
 * while ray parameters t are world distances from the ray origin: the eye for perspective
 * cameras, the plane through the eye perpendicular to the view direction for parallel ones.
 * Samples are taken at t = k * SampleDistance for integer k, so every ray's samples form a
 * lattice fixed in world space: a ray entering the volume (or a piece of it) anywhere hits the
 * same sample positions, and skipping empty space never moves a sample.
 *
 * Skipping is exact: a cube is empty only when its sample range misses the support of the
 * opacity table as it is looked up (vtkparc::OpacitySupport::FromTable), and a trilinear (or
 * nearest) sample inside a cube never leaves that range, so every skipped sample has zero
 * opacity. Rays are bounded first by the front/back depth of the scan-converted boundary faces
 * of the non-empty cubes, then sample only in non-empty cubes inside those bounds: where the
 * cell mask is used, rays march a chunk of positions at a time, the mask dropping those in
 * transparent cells, and walk the cube lattice (3D DDA) only past empty cubes; elsewhere they
 * walk every cube (CastOptions::MarchRuns).
 *
 * Nothing here includes VTK except vtkSMPTools (threads over image rows; every pixel is
 * computed by one thread alone, so images are bitwise identical for any thread count).
 */
#ifndef vtkPARCRayCaster_h
#define vtkPARCRayCaster_h

// One header per concern; this one gathers them for the mapper and the tests.
#include "vtkPARCCubeWalk.h"            // CubeWalk
#include "vtkPARCFastIntegrator.h"      // CastOptions, CastStatistics, CastRays
#include "vtkPARCPreIntegration.h"      // PreIntegrationTable
#include "vtkPARCRayGeometry.h"         // Matrix4, RayGeometry, ClipToBox
#include "vtkPARCReferenceIntegrator.h" // ReferenceFunctions, ReferenceCast
#include "vtkPARCSampling.h"            // tables, VolumeSamples, Sampler, gradients, shading
#include "vtkPARCScanConversion.h"      // Occupancy, RayBounds, ScanConvert

#endif
