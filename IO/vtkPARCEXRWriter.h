// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPARCEXRWriter
 * @brief   Writes a float RGBA image (and optional depth) as an OpenEXR file.
 *
 * Input: a 2D vtkImageData whose point data holds a 4-component float array (by default
 * "RGBA", as vtkParallelRayCastMapper::GetLastImage() gives: premultiplied colour, which is
 * what OpenEXR expects) and optionally a 1-component "Depth" array, written as channel Z.
 * Channels are 32-bit float, rows top to bottom as EXR stores them (VTK's are bottom up).
 * Errors (no input, missing or wrong arrays, a file that cannot be written) are reported with
 * vtkErrorMacro; nothing is left half-written under FileName (the file is written to a
 * temporary name and renamed).
 */
#ifndef vtkPARCEXRWriter_h
#define vtkPARCEXRWriter_h

#include "vtkPARCIOModule.h" // for export macro
#include "vtkWriter.h"

class vtkImageData;

class VTKPARCIO_EXPORT vtkPARCEXRWriter : public vtkWriter
{
public:
  static vtkPARCEXRWriter* New();
  vtkTypeMacro(vtkPARCEXRWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// File to write.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Name of the colour point array (4 components, premultiplied RGBA). Default "RGBA".
  vtkSetStringMacro(ColorArrayName);
  vtkGetStringMacro(ColorArrayName);
  ///@}

  ///@{
  /// Name of the depth point array (1 component, written as Z). Default "Depth".
  vtkSetStringMacro(DepthArrayName);
  vtkGetStringMacro(DepthArrayName);
  ///@}

protected:
  vtkPARCEXRWriter();
  ~vtkPARCEXRWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  char* ColorArrayName = nullptr;
  char* DepthArrayName = nullptr;

private:
  vtkPARCEXRWriter(const vtkPARCEXRWriter&) = delete;
  void operator=(const vtkPARCEXRWriter&) = delete;
};

#endif
