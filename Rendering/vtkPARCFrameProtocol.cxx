// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCFrameProtocol.h"

#include "vtkPARCCompositeTags.h"
#include "vtkPARCControllerTransport.h"

namespace vtkparc
{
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
