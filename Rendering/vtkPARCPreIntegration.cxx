// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCPreIntegration.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vtkparc
{
namespace
{
// The 1D tables at table coordinate s, as Lookup and LookupColor interpolate them (in double).
struct Classify
{
  const ClassificationTables& T;
  double Opacity(double s, double rgb[3]) const
  {
    const int n = this->T.Size;
    const int i = std::min(std::max(static_cast<int>(s), 0), n - 2);
    const double f = s - i;
    const float* c = this->T.Color.data() + 3 * static_cast<std::size_t>(i);
    for (int k = 0; k < 3; ++k)
    {
      rgb[k] = c[k] + f * (c[k + 3] - c[k]);
    }
    const double a = this->T.Opacity[i] + f * (this->T.Opacity[i + 1] - this->T.Opacity[i]);
    return std::min(std::max(a, 0.0), 1.0);
  }
};

// A ramp's composite: premultiplied colour and transmittance.
struct Composite
{
  double C[3] = { 0, 0, 0 };
  double T = 1;
  void Over(const double c[3], double t)
  {
    for (int k = 0; k < 3; ++k)
    {
      this->C[k] += this->T * c[k];
    }
    this->T *= t;
  }
};
} // anonymous namespace

//------------------------------------------------------------------------------
void PreIntegrationTable::Build(
  const ClassificationTables& tables, double step, double unit, int maximumSize)
{
  const int n1 = tables.Size;
  if (n1 < 2 || tables.Opacity.size() != static_cast<std::size_t>(n1) ||
    tables.Color.size() != 3 * static_cast<std::size_t>(n1) || !(step > 0) || maximumSize < 2)
  {
    throw std::invalid_argument("vtkparc: pre-integration needs prepared tables and a step > 0");
  }
  const int n = std::min(n1, maximumSize);
  const double exponent = unit > 0 ? step / unit : 1.0; // ClassificationTables::CorrectForStep's
  this->Size = n;
  this->TableSize = n1;
  this->Scale = static_cast<float>(static_cast<double>(n - 1) / (n1 - 1));
  this->Step = step;
  this->Exponent = exponent;
  this->RGBA.assign(4 * static_cast<std::size_t>(n) * n, 0.0f);
  this->UnitOpacity.assign(static_cast<std::size_t>(n) * n, 0.0f);
  this->NextVisible.assign(n1, n1);
  for (int e = n1 - 1, next = n1; e >= 0; --e)
  {
    next = tables.Opacity[e] > 0 ? e : next;
    this->NextVisible[e] = next;
  }

  const Classify classify{ tables };
  // Grid entry I sits at 1D table coordinate I * spacing (the 1D entries themselves when n = n1).
  const double spacing = static_cast<double>(n1 - 1) / (n - 1);
  // Each grid interval's sub-samples (midpoints of equal parts): log transmittance per unit
  // distance and colour, shared by every segment length. At least 8 per interval, 4 per 1D
  // entry it spans (the 1D tables are linear between entries; the integrand is not).
  const int parts = std::max(8, static_cast<int>(std::ceil(4 * spacing)));
  const std::size_t samples = static_cast<std::size_t>(n - 1) * parts;
  std::vector<double> logT(samples), color(3 * samples);
  for (int i = 0; i + 1 < n; ++i)
  {
    for (int m = 0; m < parts; ++m)
    {
      const std::size_t q = static_cast<std::size_t>(i) * parts + m;
      const double a = classify.Opacity((i + (m + 0.5) / parts) * spacing, &color[3 * q]);
      logT[q] = std::log1p(-a); // -inf where a = 1
    }
  }

  float* rgba = this->RGBA.data();
  float* unitOpacity = this->UnitOpacity.data();
  // front == back: the plain sample (CorrectForStep's formula), colour premultiplied.
  for (int i = 0; i < n; ++i)
  {
    double c[3];
    const double a = classify.Opacity(i * spacing, c);
    const double alpha = 1.0 - std::pow(1.0 - a, exponent);
    float* e = rgba + 4 * (static_cast<std::size_t>(i) * (n + 1));
    for (int k = 0; k < 3; ++k)
    {
      e[k] = static_cast<float>(c[k] * alpha);
    }
    e[3] = static_cast<float>(alpha);
    unitOpacity[static_cast<std::size_t>(i) * (n + 1)] = static_cast<float>(a);
  }

  // Segments of d grid intervals (d >= 1): each interval is crossed in step / d.
  vtkSMPTools::For(1, n, 1,
    [&](vtkIdType d0, vtkIdType d1)
    {
      std::vector<Composite> up(n - 1), down(n - 1);
      for (vtkIdType d = d0; d < d1; ++d)
      {
        // Each sub-sample's transmittance over its share of the segment: (1 - a)^(exponent / (d
        // parts)), as CorrectForStep corrects a sample for its step.
        const double share = exponent / (static_cast<double>(d) * parts);
        for (int i = 0; i + 1 < n; ++i)
        {
          Composite rise, fall;
          const std::size_t q0 = static_cast<std::size_t>(i) * parts;
          for (int m = 0; m < parts; ++m)
          {
            const std::size_t qr = q0 + m, qf = q0 + (parts - 1 - m);
            const double tr = std::exp(share * logT[qr]), tf = std::exp(share * logT[qf]);
            const double er[3] = { color[3 * qr] * (1 - tr), color[3 * qr + 1] * (1 - tr),
              color[3 * qr + 2] * (1 - tr) };
            const double ef[3] = { color[3 * qf] * (1 - tf), color[3 * qf + 1] * (1 - tf),
              color[3 * qf + 2] * (1 - tf) };
            rise.Over(er, tr);
            fall.Over(ef, tf);
          }
          up[i] = rise;
          down[i] = fall;
        }
        // Front i, back i + d (rising) and back i - d (falling), front to back.
        for (int i = 0; i < n; ++i)
        {
          for (int sign = -1; sign <= 1; sign += 2)
          {
            const int j = i + sign * static_cast<int>(d);
            if (j < 0 || j >= n)
            {
              continue;
            }
            Composite s;
            if (sign > 0)
            {
              for (int q = i; q < j; ++q)
              {
                s.Over(up[q].C, up[q].T);
              }
            }
            else
            {
              for (int q = i - 1; q >= j; --q)
              {
                s.Over(down[q].C, down[q].T);
              }
            }
            const std::size_t entry = static_cast<std::size_t>(i) + static_cast<std::size_t>(n) * j;
            float* e = rgba + 4 * entry;
            for (int k = 0; k < 3; ++k)
            {
              e[k] = static_cast<float>(s.C[k]);
            }
            e[3] = static_cast<float>(1.0 - s.T);
            unitOpacity[entry] =
              static_cast<float>(s.T > 0 ? -std::expm1(std::log(s.T) / exponent) : 1.0);
          }
        }
      }
    });
}

} // namespace vtkparc
