// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCControllerTransport.h
 * @brief  vtkparc::Transport over a vtkMultiProcessController: the one file that talks MPI.
 *
 * With a vtkMPIController the sends are non-blocking (every exchange pattern of the
 * compositing schedules is then deadlock-free, and a rank can post a message and go on);
 * with any other controller the lower rank of a pair sends first, which suffices for the
 * pairwise exchanges and the gathers, and the operations that need non-blocking messages
 * (posted sends, the all-to-all key exchange) are not offered (IsNonBlocking() is false).
 */
#ifndef vtkPARCControllerTransport_h
#define vtkPARCControllerTransport_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCCompositor.h" // for Transport

#include <memory>
#include <vector>

class vtkMultiProcessController;

namespace vtkparc
{
class VTKPARCRENDERING_EXPORT ControllerTransport : public Transport
{
public:
  explicit ControllerTransport(vtkMultiProcessController* controller);
  ~ControllerTransport() override;
  ControllerTransport(const ControllerTransport&) = delete;
  ControllerTransport& operator=(const ControllerTransport&) = delete;

  vtkMultiProcessController* GetController() const { return this->Controller; }
  /// Whether the controller is a vtkMPIController (non-blocking messages available).
  bool IsNonBlocking() const;
  int GetRank() const override;
  int GetSize() const override;

  void SendReceive(
    int to, const std::vector<float>& out, int from, std::vector<float>& in, int tag) override;
  /// With MPI: returns at once; the buffer is kept until CompleteSends().
  void Post(int to, std::vector<float>&& out, int tag) override;
  /// A fixed-length message of doubles under `tag` itself (MPI only), kept until CompleteSends().
  void PostDoubles(int to, std::vector<double>&& out, int tag);
  /// Receive a fixed-length message of doubles sent by PostDoubles.
  void ReceiveDoubles(int from, double* values, int count, int tag);
  /// Wait until every posted message has left (their buffers are then freed).
  void CompleteSends();

  /**
   * All-to-all exchange of `count` ints (MPI only), in two halves so that a rank can work
   * while the others' messages travel: BeginExchange posts `mine` to every other rank and
   * posts the receives into `all` (count per rank, this rank's own entry filled at once),
   * EndExchange waits for both. `all` must stay alive and unresized in between.
   */
  void BeginExchange(const int* mine, int count, int tag, std::vector<int>& all);
  void EndExchange();

private:
  void SendTo(int to, const std::vector<float>& out, int tag);
  void ReceiveFrom(int from, std::vector<float>& in, int tag);

  vtkMultiProcessController* Controller;
  struct vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
};

/// Every rank of `controller` learns whether all are ok (a logical and; a collective).
VTKPARCRENDERING_EXPORT bool AllRanksOk(vtkMultiProcessController* controller, bool ok);

} // namespace vtkparc

#endif
