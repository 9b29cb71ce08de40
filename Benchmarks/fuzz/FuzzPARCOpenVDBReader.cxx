// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for vtkPARCOpenVDBReader (benchmark-side, not in CI; built and run by
// run_fuzz.sh with clang's -fsanitize=fuzzer,address,undefined). Each input is written as a
// .vdb file and read the way a pipeline reads it: UpdateInformation, the whole extent, one
// sub-extent, the sparse cube ranges. Errors are expected (and silenced); a crash, a hang, a
// sanitizer report or an allocation over the fuzzer's limit is a finding.
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPARCOpenVDBReader.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>

#include <unistd.h>

// OpenVDB trusts length fields: a damaged string or array length becomes one allocation of up to
// 4 GiB before the read fails (finding 1 of results/fuzz_vdb.md), which libFuzzer would report
// on nearly every input. Here an allocation over 64 MiB throws std::bad_alloc, as it can in any
// process, so that the fuzzer goes on to what lies past it (the reader must turn it into an
// error). The replacement new/delete use malloc/free, which ASan still checks.
void* operator new(std::size_t n)
{
  if (n > (std::size_t(64) << 20))
  {
    throw std::bad_alloc();
  }
  if (void* p = std::malloc(n ? n : 1))
  {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n)
{
  return operator new(n);
}
void operator delete(void* p) noexcept
{
  std::free(p);
}
void operator delete[](void* p) noexcept
{
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept
{
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept
{
  std::free(p);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string path = "/tmp/fuzz-vdb-" + std::to_string(getpid()) + ".vdb";
  vtkObject::GlobalWarningDisplayOff();
  if (FILE* f = std::fopen(path.c_str(), "wb"))
  {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  vtkNew<vtkPARCOpenVDBReader> reader;
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  if (reader->GetSelectedGridName())
  {
    const int* b = reader->GetActiveBoundingBox();
    // Densify only boxes a fuzzing process can hold (the reader itself refuses only what
    // exceeds the machine's memory); a corner sub-box of at most 64^3 otherwise.
    const double samples = (b[1] - b[0] + 1.0) * (b[3] - b[2] + 1.0) * (b[5] - b[4] + 1.0);
    if (samples <= 64.0 * 64 * 64)
    {
      reader->Update();
    }
    int sub[6];
    for (int a = 0; a < 3; ++a)
    {
      sub[2 * a] = b[2 * a];
      sub[2 * a + 1] = b[2 * a] + (b[2 * a + 1] - b[2 * a] < 63 ? b[2 * a + 1] - b[2 * a] : 63);
    }
    reader->UpdateExtent(sub);
    reader->ComputeSparseCubeRanges(3, nullptr);
  }
  return 0;
}
