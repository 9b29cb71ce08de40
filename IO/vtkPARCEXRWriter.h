// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPARCEXRWriter
 * @brief   Writes a float RGBA image (and optional depth) as an OpenEXR file.
 *
 * Input: a 2D vtkImageData whose point data holds a 4-component float array (by default
 * "RGBA", as vtkParallelRayCastMapper::GetLastImage() gives: premultiplied colour, which is
 * what OpenEXR expects) and optionally a 1-component "Depth" array, written as channel Z.
 * Channels are 32-bit float (or 16-bit half for RGBA with HalfFloat), rows top to bottom as
 * EXR stores them (VTK's are bottom up), compressed with one of OpenEXR's lossless methods
 * (Compression; ZIP by default). Float channels read back bit for bit.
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

  ///@{
  /**
   * Write RGBA as 16-bit half floats (Imath's round to nearest even) instead of
   * 32-bit floats: half the size, about 3 decimal digits. Depth (Z) stays 32-bit float: half
   * precision is far too coarse for distances. Default off.
   */
  vtkSetMacro(HalfFloat, bool);
  vtkGetMacro(HalfFloat, bool);
  vtkBooleanMacro(HalfFloat, bool);
  ///@}

  /// The lossless compressions OpenEXR offers (the lossy ones, PXR24, B44, DWA, are left out).
  enum CompressionType
  {
    NO_COMPRESSION = 0,
    RLE = 1,  ///< run-length
    ZIPS = 2, ///< zlib, one scan line per block
    ZIP = 3,  ///< zlib, 16 scan lines per block (the default)
    PIZ = 4   ///< wavelet + Huffman
  };

  ///@{
  /// How the pixels are compressed: one of CompressionType, all lossless. Default ZIP.
  vtkSetClampMacro(Compression, int, NO_COMPRESSION, PIZ);
  vtkGetMacro(Compression, int);
  void SetCompressionToNone() { this->SetCompression(NO_COMPRESSION); }
  void SetCompressionToRLE() { this->SetCompression(RLE); }
  void SetCompressionToZIPS() { this->SetCompression(ZIPS); }
  void SetCompressionToZIP() { this->SetCompression(ZIP); }
  void SetCompressionToPIZ() { this->SetCompression(PIZ); }
  ///@}

protected:
  vtkPARCEXRWriter();
  ~vtkPARCEXRWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;
  char* ColorArrayName = nullptr;
  char* DepthArrayName = nullptr;
  bool HalfFloat = false;
  int Compression = ZIP;

private:
  vtkPARCEXRWriter(const vtkPARCEXRWriter&) = delete;
  void operator=(const vtkPARCEXRWriter&) = delete;
};

#endif
