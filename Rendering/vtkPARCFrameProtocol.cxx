// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCFrameProtocol.h"

#include "vtkPARCCompositeTags.h"
#include "vtkPARCControllerTransport.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

namespace vtkparc
{
namespace
{
// Digests of what shapes the picture, for the frame key: every node of the transfer
// functions (with midpoint and sharpness), their ranges and options, and the property.
void AddFunction(FrameKey& key, vtkPiecewiseFunction* f)
{
  key.Add(f ? f->GetSize() : -1);
  if (!f)
  {
    return;
  }
  double node[4];
  for (int i = 0; i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, node);
    key.Add(node, 4);
  }
  key.Add(f->GetRange(), 2);
  key.Add(static_cast<int>(f->GetClamping()));
  key.Add(static_cast<int>(f->GetUseLogScale()));
}

void AddFunction(FrameKey& key, vtkColorTransferFunction* f)
{
  key.Add(f ? f->GetSize() : -1);
  if (!f)
  {
    return;
  }
  double node[6];
  for (int i = 0; i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, node);
    key.Add(node, 6);
  }
  key.Add(f->GetRange(), 2);
  const int options[6] = { static_cast<int>(f->GetClamping()), f->GetColorSpace(),
    static_cast<int>(f->GetHSVWrap()), f->GetScale(), static_cast<int>(f->GetUseBelowRangeColor()),
    static_cast<int>(f->GetUseAboveRangeColor()) };
  key.Add(options, 6);
  key.Add(f->GetBelowRangeColor(), 3);
  key.Add(f->GetAboveRangeColor(), 3);
}

void AddProperty(FrameKey& key, vtkVolumeProperty* p)
{
  key.Add(p ? 1 : 0);
  if (!p)
  {
    return;
  }
  const int flags[5] = { p->GetColorChannels(), p->GetShade(), p->GetInterpolationType(),
    p->GetDisableGradientOpacity(), p->HasGradientOpacity() ? 1 : 0 };
  key.Add(flags, 5);
  const double values[5] = { p->GetScalarOpacityUnitDistance(), p->GetAmbient(), p->GetDiffuse(),
    p->GetSpecular(), p->GetSpecularPower() };
  key.Add(values, 5);
  AddFunction(key, p->GetScalarOpacity());
  if (p->GetColorChannels() == 3)
  {
    AddFunction(key, p->GetRGBTransferFunction());
  }
  else
  {
    AddFunction(key, p->GetGrayTransferFunction());
  }
  if (!p->GetDisableGradientOpacity() && p->HasGradientOpacity())
  {
    AddFunction(key, p->GetGradientOpacity());
  }
}

} // anonymous namespace

void FrameKey::AddVolumeProperty(vtkVolumeProperty* property)
{
  AddProperty(*this, property);
}

void FrameProtocol::Post(
  ControllerTransport& transport, const FrameKey& key, bool ready, const FrameKey* picture)
{
  this->Mine[0] = ready ? 1 : 0;
  this->Mine[1] = static_cast<int>(key.Hash & 0xffffffffu);
  this->Mine[2] = static_cast<int>(key.Hash >> 32);
  // The picture digest, folded to 32 bits.
  this->Mine[3] =
    picture ? static_cast<int>((picture->Hash ^ (picture->Hash >> 32)) & 0xffffffffu) : 0;
  transport.BeginExchange(this->Mine, 4, Tags::FrameKey, this->All);
}

FrameProtocol::Agreement FrameProtocol::Wait(ControllerTransport& transport)
{
  transport.EndExchange();
  Agreement agreement;
  agreement.Agree = agreement.AllReady = true;
  for (std::size_t r = 0; 4 * r < this->All.size(); ++r)
  {
    agreement.AllReady = agreement.AllReady && this->All[4 * r] == 1;
    agreement.PictureAgree = agreement.PictureAgree && this->All[4 * r + 3] == this->Mine[3];
    agreement.Agree = agreement.Agree && this->All[4 * r + 1] == this->Mine[1] &&
      this->All[4 * r + 2] == this->Mine[2] && this->All[4 * r + 3] == this->Mine[3];
  }
  return agreement;
}

void FrameProtocol::MarkSynchronized(const std::vector<vtkMTimeType>& stamp)
{
  this->Synchronized = true;
  this->Stamp = stamp;
}

} // namespace vtkparc
