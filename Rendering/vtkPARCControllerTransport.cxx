// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCControllerTransport.h"

#include "vtkCommunicator.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMultiProcessController.h"
#include "vtk_mpi.h"

#include <algorithm>
#include <list>
#include <stdexcept>
#include <string>

namespace vtkparc
{
struct ControllerTransport::vtkInternals
{
  struct PendingSend
  {
    int Length = 0;
    std::vector<float> Floats;
    std::vector<double> Doubles;
    vtkMPICommunicator::Request LengthRequest, DataRequest;
    int Requests = 0;
  };

  vtkMPIController* MPI = nullptr;
  std::list<PendingSend> Pending; // stable addresses for MPI
  // The exchange in flight: a send and a receive per peer (this rank's own entry unused).
  std::vector<vtkMPICommunicator::Request> ExchangeSends, ExchangeReceives;
  std::vector<int> ExchangePeers;

  vtkMPIController& RequireMPI(const char* what) const
  {
    if (!this->MPI)
    {
      throw std::logic_error(std::string(what) + " needs a vtkMPIController");
    }
    return *this->MPI;
  }
};

//------------------------------------------------------------------------------
ControllerTransport::ControllerTransport(vtkMultiProcessController* c)
  : Controller(c)
  , Internals(new vtkInternals)
{
  this->Internals->MPI = vtkMPIController::SafeDownCast(c);
}

ControllerTransport::~ControllerTransport()
{
  int finalized = 1;
  if (this->Internals->MPI)
  {
    MPI_Finalized(&finalized);
  }
  if (!finalized)
  {
    this->CompleteSends();
    this->EndExchange();
  }
}

bool ControllerTransport::IsNonBlocking() const
{
  return this->Internals->MPI != nullptr;
}

int ControllerTransport::GetRank() const
{
  return this->Controller->GetLocalProcessId();
}

int ControllerTransport::GetSize() const
{
  return this->Controller->GetNumberOfProcesses();
}

//------------------------------------------------------------------------------
void ControllerTransport::SendReceive(
  int to, const std::vector<float>& out, int from, std::vector<float>& in, int tag)
{
  int length = static_cast<int>(out.size());
  if (vtkMPIController* mpi = this->Internals->MPI)
  {
    vtkMPICommunicator::Request lengthRequest, dataRequest;
    if (to >= 0)
    {
      mpi->NoBlockSend(&length, 1, to, 2 * tag, lengthRequest);
      mpi->NoBlockSend(out.data(), length, to, 2 * tag + 1, dataRequest);
    }
    if (from >= 0)
    {
      this->ReceiveFrom(from, in, tag);
    }
    if (to >= 0)
    {
      lengthRequest.Wait();
      dataRequest.Wait();
    }
    return;
  }
  const bool sendFirst = to >= 0 && (from < 0 || this->GetRank() < from);
  if (sendFirst || from < 0)
  {
    this->SendTo(to, out, tag);
  }
  if (from >= 0)
  {
    this->ReceiveFrom(from, in, tag);
  }
  if (!sendFirst && to >= 0 && from >= 0)
  {
    this->SendTo(to, out, tag);
  }
}

//------------------------------------------------------------------------------
void ControllerTransport::Post(int to, std::vector<float>&& out, int tag)
{
  vtkMPIController* mpi = this->Internals->MPI;
  if (!mpi)
  {
    this->SendTo(to, out, tag);
    return;
  }
  this->Internals->Pending.emplace_back();
  vtkInternals::PendingSend& p = this->Internals->Pending.back();
  p.Floats = std::move(out);
  p.Length = static_cast<int>(p.Floats.size());
  mpi->NoBlockSend(&p.Length, 1, to, 2 * tag, p.LengthRequest);
  mpi->NoBlockSend(p.Floats.data(), p.Length, to, 2 * tag + 1, p.DataRequest);
  p.Requests = 2;
}

void ControllerTransport::PostDoubles(int to, std::vector<double>&& out, int tag)
{
  vtkMPIController& mpi = this->Internals->RequireMPI("PostDoubles");
  this->Internals->Pending.emplace_back();
  vtkInternals::PendingSend& p = this->Internals->Pending.back();
  p.Doubles = std::move(out);
  mpi.NoBlockSend(p.Doubles.data(), static_cast<int>(p.Doubles.size()), to, tag, p.DataRequest);
  p.Requests = 1;
}

void ControllerTransport::ReceiveDoubles(int from, double* values, int count, int tag)
{
  this->Controller->Receive(values, static_cast<vtkIdType>(count), from, tag);
}

void ControllerTransport::CompleteSends()
{
  for (vtkInternals::PendingSend& p : this->Internals->Pending)
  {
    if (p.Requests == 2)
    {
      p.LengthRequest.Wait();
    }
    p.DataRequest.Wait();
  }
  this->Internals->Pending.clear();
}

//------------------------------------------------------------------------------
void ControllerTransport::BeginExchange(const int* mine, int count, int tag, std::vector<int>& all)
{
  vtkMPIController& mpi = this->Internals->RequireMPI("BeginExchange");
  const int ranks = this->GetSize(), rank = this->GetRank();
  all.resize(static_cast<std::size_t>(count) * ranks);
  this->Internals->ExchangeSends.assign(ranks, vtkMPICommunicator::Request());
  this->Internals->ExchangeReceives.assign(ranks, vtkMPICommunicator::Request());
  this->Internals->ExchangePeers.clear();
  for (int r = 0; r < ranks; ++r)
  {
    if (r != rank)
    {
      this->Internals->ExchangePeers.push_back(r);
      // A const buffer MPI only reads from.
      mpi.NoBlockSend(const_cast<int*>(mine), count, r, tag, this->Internals->ExchangeSends[r]);
      mpi.NoBlockReceive(&all[static_cast<std::size_t>(count) * r], count, r, tag,
        this->Internals->ExchangeReceives[r]);
    }
  }
  std::copy(mine, mine + count, &all[static_cast<std::size_t>(count) * rank]);
}

void ControllerTransport::EndExchange()
{
  // Touches only the requests, not the controller: it runs from the destructor too, when the
  // controller may be gone.
  auto& sends = this->Internals->ExchangeSends;
  auto& receives = this->Internals->ExchangeReceives;
  for (int r : this->Internals->ExchangePeers)
  {
    receives[r].Wait();
    sends[r].Wait();
  }
  this->Internals->ExchangePeers.clear();
  sends.clear();
  receives.clear();
}

//------------------------------------------------------------------------------
bool AllRanksOk(vtkMultiProcessController* c, bool ok)
{
  int local = ok ? 1 : 0, global = 0;
  c->AllReduce(&local, &global, 1, vtkCommunicator::MIN_OP);
  return global == 1;
}

//------------------------------------------------------------------------------
void ControllerTransport::SendTo(int to, const std::vector<float>& out, int tag)
{
  if (to < 0)
  {
    return;
  }
  int length = static_cast<int>(out.size());
  this->Controller->Send(&length, 1, to, 2 * tag);
  this->Controller->Send(out.data(), length, to, 2 * tag + 1);
}

void ControllerTransport::ReceiveFrom(int from, std::vector<float>& in, int tag)
{
  int length = 0;
  this->Controller->Receive(&length, 1, from, 2 * tag);
  in.resize(static_cast<std::size_t>(std::max(length, 0)));
  this->Controller->Receive(in.data(), length, from, 2 * tag + 1);
}

} // namespace vtkparc
