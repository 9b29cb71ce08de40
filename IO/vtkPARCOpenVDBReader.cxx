// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCOpenVDBReader.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCSparseCubes.h"
#include "vtkPARCSparseVolume.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"

#include <openvdb/io/File.h>
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

vtkStandardNewMacro(vtkPARCOpenVDBReader);

namespace
{
/// A reader error: its message names the file, the grid and what is wrong.
struct ReadError
{
  std::string Message;
};

void InitializeOpenVDB()
{
  // openvdb::initialize registers grid and map types; once per process is enough.
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

/// Open `path` as a VDB file, turning OpenVDB's exceptions into messages that say what is wrong.
void OpenFile(openvdb::io::File& file, const std::string& path, bool delayLoad)
{
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
  {
    throw ReadError{ "Cannot read '" + path + "': no such file." };
  }
  if (!S_ISREG(st.st_mode))
  {
    throw ReadError{ "Cannot read '" + path + "': not a regular file." };
  }
  try
  {
    file.open(delayLoad);
  }
  catch (const std::exception& e)
  {
    throw ReadError{ "Cannot read '" + path + "' as an OpenVDB file: " + e.what() };
  }
}

/// Files up to this size are parsed completely once before OpenVDB's own reader sees them.
constexpr long long ValidatedFileBytes = 64LL << 20;

/**
 * Parse the whole of a (small) file through a stream that throws at its end. OpenVDB's reader
 * does not check its stream while reading a tree's topology: a damaged tile count in a root
 * node makes it loop up to 2^32 times past the end of the file (minutes; found by fuzzing, see
 * Benchmarks/results/fuzz_vdb.md). Here a read past the end throws at once, so a damaged file is
 * an error, not a hang. Larger files are left to OpenVDB (a full parse would read them whole).
 */
void ValidateSmallFile(const std::string& path, long long size)
{
  if (size > ValidatedFileBytes)
  {
    return;
  }
  {
    // Only files that start like a VDB file: anything else is left to OpenVDB, whose message
    // ("not a VDB file") says what is wrong.
    std::ifstream magic(path, std::ios::binary);
    std::int32_t word = 0;
    if (!magic.read(reinterpret_cast<char*>(&word), sizeof word) || word != 0x56444220)
    {
      return;
    }
  }
  try
  {
    std::ifstream in(path, std::ios::binary);
    in.exceptions(std::ios::failbit | std::ios::badbit | std::ios::eofbit);
    openvdb::io::Stream stream(in, /*delayLoad=*/false);
    stream.getGrids();
  }
  catch (const std::exception& e)
  {
    throw ReadError{ "Cannot read '" + path +
      "': the file is truncated or damaged (it ends inside its data: " + e.what() + ")." };
  }
}

/// Where index i along `axis` lands: the world point of index 0 plus i times the spacing.
struct AxisAlignedMap
{
  double Origin[3];
  double Spacing[3];
};

/// The grid's transform as origin + spacing, or an error naming the map.
AxisAlignedMap ToAxisAligned(const openvdb::math::Transform& t, const std::string& where)
{
  if (!t.isLinear())
  {
    throw ReadError{ where + " has a " + t.mapType() +
      " transform; only axis-aligned scale and translation can be read as image data." };
  }
  AxisAlignedMap m;
  const openvdb::Vec3d o = t.indexToWorld(openvdb::Vec3d(0.0, 0.0, 0.0));
  for (int a = 0; a < 3; ++a)
  {
    m.Origin[a] = o[a];
    openvdb::Vec3d unit(0.0, 0.0, 0.0);
    unit[a] = 1.0;
    const openvdb::Vec3d e = t.indexToWorld(unit) - o;
    const double along = e[a];
    const double across = std::max(std::abs(e[(a + 1) % 3]), std::abs(e[(a + 2) % 3]));
    if (!(along > 0.0) || !std::isfinite(along) || across > 1e-9 * along)
    {
      std::ostringstream os;
      os << where << " has a transform that is not an axis-aligned scale and translation ("
         << t.mapType() << " map: index axis "
         << "xyz"[a] << " goes to (" << e[0] << ", " << e[1] << ", " << e[2]
         << ")); it cannot be read as image data.";
      throw ReadError{ os.str() };
    }
    m.Spacing[a] = along;
  }
  return m;
}

/// A grid read with its tree, as float or double; anything else is an error.
template <typename GridT>
typename GridT::ConstPtr AsGrid(const openvdb::GridBase::Ptr& grid)
{
  return openvdb::gridConstPtrCast<GridT>(grid);
}

/// A regular file's (size, modification time in ns): what tells a file changed; (-1, -1) when
/// `path` is not a regular file.
std::pair<long long, long long> FileKey(const std::string& path)
{
  struct stat st;
  if (stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
  {
    return { -1, -1 };
  }
  return { static_cast<long long>(st.st_size),
    static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec };
}
} // anonymous namespace

//------------------------------------------------------------------------------
struct vtkPARCOpenVDBReader::Internals
{
  std::vector<std::string> Names;
  std::vector<std::string> Types;
  std::string Selected;  ///< the grid in use; empty: none (bad file or grid)
  bool IsDouble = false; ///< its value type
  AxisAlignedMap Map{};  ///< its transform
  vtkSmartPointer<vtkImageData> RangeImage;
  vtkNew<vtkStringArray> ScalarNames;
  std::string ValidatedPath; ///< the last file ValidateSmallFile accepted, and its (size, mtime)
  std::pair<long long, long long> ValidatedKey{ -1, -1 };
  /// The tree of the last sparse read that built no bricks, for the request that asks for its
  /// bricks (see SparseOutput), with what it was read from: file, (size, mtime), grid, box.
  openvdb::GridBase::Ptr KeptGrid;
  std::string KeptPath, KeptName;
  std::pair<long long, long long> KeptKey{ -1, -1 };
  openvdb::CoordBBox KeptBox;

  void Clear()
  {
    this->Names.clear();
    this->Types.clear();
    this->Selected.clear();
  }

  /// Read the selected grid (all of it, or the part over index box `clip`), with its tree.
  openvdb::GridBase::Ptr Read(const std::string& path, const openvdb::CoordBBox* clip) const
  {
    openvdb::io::File file(path);
    // No delayed loading: a tree read lazily from a damaged file crashed OpenVDB when it was
    // destroyed (found by fuzzing); clip-on-read still skips the leaves outside the box.
    OpenFile(file, path, /*delayLoad=*/false);
    openvdb::GridBase::Ptr grid;
    try
    {
      if (clip)
      {
        // OpenVDB clips on read: leaf buffers outside the world box are skipped in the
        // stream, not loaded. Half a voxel of margin keeps every sample of `clip` inside it.
        const openvdb::Vec3d lo(
          clip->min().x() - 0.5, clip->min().y() - 0.5, clip->min().z() - 0.5);
        const openvdb::Vec3d hi(
          clip->max().x() + 0.5, clip->max().y() + 0.5, clip->max().z() + 0.5);
        openvdb::Vec3d wlo, whi;
        for (int a = 0; a < 3; ++a)
        {
          wlo[a] = this->Map.Origin[a] + lo[a] * this->Map.Spacing[a];
          whi[a] = this->Map.Origin[a] + hi[a] * this->Map.Spacing[a];
        }
        grid = file.readGrid(this->Selected, openvdb::BBoxd(wlo, whi));
      }
      else
      {
        grid = file.readGrid(this->Selected);
      }
    }
    catch (const std::exception& e)
    {
      throw ReadError{ "Cannot read grid '" + this->Selected + "' of '" + path +
        "' (a truncated or damaged file?): " + e.what() };
    }
    if (!grid)
    {
      throw ReadError{ "Cannot read grid '" + this->Selected + "' of '" + path + "'." };
    }
    return grid;
  }
};

//------------------------------------------------------------------------------
vtkPARCOpenVDBReader::vtkPARCOpenVDBReader()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(0);
  InitializeOpenVDB();
}

vtkPARCOpenVDBReader::~vtkPARCOpenVDBReader()
{
  this->SetFileName(nullptr);
  this->SetGridName(nullptr);
}

int vtkPARCOpenVDBReader::GetNumberOfGrids() const
{
  return static_cast<int>(this->Internal->Names.size());
}

const char* vtkPARCOpenVDBReader::GetGridNameByIndex(int i) const
{
  const auto& n = this->Internal->Names;
  return i >= 0 && i < static_cast<int>(n.size()) ? n[i].c_str() : nullptr;
}

const char* vtkPARCOpenVDBReader::GetGridTypeByIndex(int i) const
{
  const auto& t = this->Internal->Types;
  return i >= 0 && i < static_cast<int>(t.size()) ? t[i].c_str() : nullptr;
}

vtkStringArray* vtkPARCOpenVDBReader::GetScalarGridNames()
{
  Internals& in = *this->Internal;
  in.ScalarNames->Initialize();
  for (std::size_t i = 0; i < in.Names.size(); ++i)
  {
    if (in.Types[i] == "float" || in.Types[i] == "double")
    {
      in.ScalarNames->InsertNextValue(in.Names[i]);
    }
  }
  return in.ScalarNames;
}

const char* vtkPARCOpenVDBReader::GetSelectedGridName() const
{
  return this->Internal->Selected.empty() ? nullptr : this->Internal->Selected.c_str();
}

//------------------------------------------------------------------------------
int vtkPARCOpenVDBReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  in.Clear();
  this->BackgroundValue = 0.0;
  this->ActiveVoxelCount = 0;
  for (int a = 0; a < 3; ++a)
  {
    this->ActiveBoundingBox[2 * a] = 0;
    this->ActiveBoundingBox[2 * a + 1] = -1;
  }
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "No FileName.");
    return 0;
  }
  const std::string path = this->FileName;
  try
  {
    // The whole file, once, where it is small (see ValidateSmallFile): before OpenVDB opens it
    // (File::open already reads trees when the file has no grid offsets).
    const auto key = FileKey(path);
    if (key.first >= 0)
    {
      if (in.ValidatedPath != path || in.ValidatedKey != key)
      {
        in.ValidatedPath.clear();
        ValidateSmallFile(path, key.first);
        in.ValidatedPath = path;
        in.ValidatedKey = key;
      }
    }
    // 1. The grid list: descriptors and metadata only, no trees.
    openvdb::GridPtrVecPtr metas;
    {
      openvdb::io::File file(path);
      OpenFile(file, path, /*delayLoad=*/true);
      try
      {
        metas = file.readAllGridMetadata();
      }
      catch (const std::exception& e)
      {
        throw ReadError{ "Cannot read the grid list of '" + path +
          "' (a truncated or damaged file?): " + e.what() };
      }
    }
    int chosen = -1;
    for (const auto& g : *metas)
    {
      in.Names.push_back(g->getName());
      in.Types.push_back(g->valueType());
    }
    auto scalar = [](const std::string& type) { return type == "float" || type == "double"; };
    const std::string wanted = this->GridName ? this->GridName : "";
    std::string list;
    for (std::size_t i = 0; i < in.Names.size(); ++i)
    {
      list += (i ? ", '" : "'") + in.Names[i] + "' (" + in.Types[i] + ")";
      if (chosen < 0 && (wanted.empty() ? scalar(in.Types[i]) : in.Names[i] == wanted))
      {
        chosen = static_cast<int>(i);
      }
    }
    if (in.Names.empty())
    {
      throw ReadError{ "'" + path + "' holds no grids." };
    }
    if (chosen < 0)
    {
      throw ReadError{ wanted.empty()
          ? "'" + path + "' holds no float or double scalar grid; its grids: " + list + "."
          : "'" + path + "' has no grid named '" + wanted + "'; its grids: " + list + "." };
    }
    const std::string where = "Grid '" + in.Names[chosen] + "' of '" + path + "'";
    if (!scalar(in.Types[chosen]))
    {
      throw ReadError{ where + " holds " + in.Types[chosen] +
        " values; only float and double scalar grids can be read." };
    }
    const openvdb::GridBase::Ptr& meta = (*metas)[chosen];
    in.Map = ToAxisAligned(meta->constTransform(), where);
    in.Selected = in.Names[chosen];
    in.IsDouble = in.Types[chosen] == "double";

    // 2. Background and active voxels. The bounding box and count come from the statistics
    //    OpenVDB writes with each grid; then only the topology and the leaf at one corner are
    //    read (a one-voxel clip), for the background. A grid written without statistics is read
    //    whole once, to count.
    openvdb::CoordBBox box;
    const auto bmin =
      meta->getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MIN);
    const auto bmax =
      meta->getMetadata<openvdb::Vec3IMetadata>(openvdb::GridBase::META_FILE_BBOX_MAX);
    const auto count =
      meta->getMetadata<openvdb::Int64Metadata>(openvdb::GridBase::META_FILE_VOXEL_COUNT);
    const bool stats = bmin && bmax && count;
    const openvdb::CoordBBox corner = stats
      ? openvdb::CoordBBox(openvdb::Coord(bmin->value()), openvdb::Coord(bmin->value()))
      : openvdb::CoordBBox();
    const openvdb::GridBase::Ptr grid = in.Read(path, stats ? &corner : nullptr);
    if (stats)
    {
      box = openvdb::CoordBBox(openvdb::Coord(bmin->value()), openvdb::Coord(bmax->value()));
      this->ActiveVoxelCount = static_cast<vtkIdType>(count->value());
    }
    else
    {
      box = grid->evalActiveVoxelBoundingBox();
      this->ActiveVoxelCount = static_cast<vtkIdType>(grid->activeVoxelCount());
    }
    if (in.IsDouble)
    {
      this->BackgroundValue = AsGrid<openvdb::DoubleGrid>(grid)->background();
    }
    else
    {
      this->BackgroundValue = AsGrid<openvdb::FloatGrid>(grid)->background();
    }
    if (this->ActiveVoxelCount <= 0 || box.empty())
    {
      throw ReadError{ where + " has no active voxels: there is nothing to read." };
    }
    for (int a = 0; a < 3; ++a)
    {
      this->ActiveBoundingBox[2 * a] = box.min()[a];
      this->ActiveBoundingBox[2 * a + 1] = box.max()[a];
    }
  }
  catch (const ReadError& e)
  {
    in.Selected.clear();
    vtkErrorMacro(<< e.Message);
    return 0;
  }
  catch (const std::exception& e)
  {
    in.Selected.clear();
    vtkErrorMacro(<< "Cannot read '" << path << "': " << e.what());
    return 0;
  }

  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), this->ActiveBoundingBox, 6);
  outInfo->Set(vtkDataObject::ORIGIN(), in.Map.Origin, 3);
  outInfo->Set(vtkDataObject::SPACING(), in.Map.Spacing, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, in.IsDouble ? VTK_DOUBLE : VTK_FLOAT, 1);
  // Whether a sparse request is answered sparse (RequestData): consumers keep their cube size.
  if (this->SparseOutput && !in.IsDouble)
  {
    outInfo->Set(vtkPARCSparseVolume::SPARSE_SOURCE(), 1);
  }
  else
  {
    outInfo->Remove(vtkPARCSparseVolume::SPARSE_SOURCE());
  }
  return 1;
}

//------------------------------------------------------------------------------
namespace
{
template <typename GridT>
void Densify(const openvdb::GridBase::Ptr& base, const openvdb::CoordBBox& box, void* out)
{
  using ValueT = typename GridT::ValueType;
  const typename GridT::ConstPtr grid = AsGrid<GridT>(base);
  // LayoutXYZ: x fastest, VTK's point order; written straight into the VTK array.
  openvdb::tools::Dense<ValueT, openvdb::tools::LayoutXYZ> dense(box, static_cast<ValueT*>(out));
  openvdb::tools::copyToDense(*grid, dense);
}
} // anonymous namespace

int vtkPARCOpenVDBReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  if (!output || in.Selected.empty())
  {
    vtkErrorMacro(<< "No grid to read (see the error of RequestInformation).");
    return 0;
  }
  int ext[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), ext);
  bool whole = true;
  for (int a = 0; a < 3; ++a)
  {
    ext[2 * a] = std::max(ext[2 * a], this->ActiveBoundingBox[2 * a]);
    ext[2 * a + 1] = std::min(ext[2 * a + 1], this->ActiveBoundingBox[2 * a + 1]);
    whole = whole && ext[2 * a] == this->ActiveBoundingBox[2 * a] &&
      ext[2 * a + 1] == this->ActiveBoundingBox[2 * a + 1];
  }
  output->SetExtent(ext);
  output->SetOrigin(in.Map.Origin);
  output->SetSpacing(in.Map.Spacing);
  vtkPARCSparseVolume::SetData(output, nullptr);
  // The request is for this execution (the consumer asks again when it updates).
  int cubeSize[3] = { 0, 0, 0 };
  int cubeExt[6];
  std::copy(ext, ext + 6, cubeExt);
  const bool sparse =
    this->SparseOutput && !in.IsDouble && outInfo->Has(vtkPARCSparseVolume::REQUEST_CUBE_SIZE());
  vtkparc::OpacitySupport load;
  bool loadSome = false;
  int apron = 1;
  if (sparse)
  {
    outInfo->Get(vtkPARCSparseVolume::REQUEST_CUBE_SIZE(), cubeSize);
    if (outInfo->Has(vtkPARCSparseVolume::REQUEST_CUBE_EXTENT()))
    {
      outInfo->Get(vtkPARCSparseVolume::REQUEST_CUBE_EXTENT(), cubeExt);
    }
    loadSome = vtkPARCSparseVolume::GetLoadRequest(outInfo, load);
    if (outInfo->Has(vtkPARCSparseVolume::REQUEST_BRICK_APRON()))
    {
      apron = outInfo->Get(vtkPARCSparseVolume::REQUEST_BRICK_APRON()) > 0 ? 1 : 0;
    }
  }
  else
  {
    in.KeptGrid.reset(); // the request its tree was kept for did not come
  }
  outInfo->Remove(vtkPARCSparseVolume::REQUEST_CUBE_SIZE());
  outInfo->Remove(vtkPARCSparseVolume::REQUEST_CUBE_EXTENT());
  outInfo->Remove(vtkPARCSparseVolume::REQUEST_LOAD_SUPPORT());
  outInfo->Remove(vtkPARCSparseVolume::REQUEST_BRICK_APRON());
  if (ext[0] > ext[1] || ext[2] > ext[3] || ext[4] > ext[5])
  {
    return 1; // an empty request (a rank with nothing to do) gets an empty image
  }
  if (sparse)
  {
    return this->RequestSparseData(
      outInfo, ext, cubeSize, cubeExt, loadSome ? &load : nullptr, apron);
  }
  // The dense box can be far larger than the memory (a 2048^3 grid is 32 GiB of float): a
  // failed allocation is an error naming the size, never a write through a null pointer.
  const std::int64_t count =
    static_cast<std::int64_t>(ext[1] - ext[0] + 1) * (ext[3] - ext[2] + 1) * (ext[5] - ext[4] + 1);
  const int bytes = in.IsDouble ? 8 : 4;
  // Allocated here, not by vtkDataArray: VTK 9.2 aborts the process when an array cannot be
  // allocated. malloc fails cleanly, and the array takes the buffer over (freed with free).
  // More than the machine's physical memory never fits, even where overcommit lets malloc
  // succeed (the pages would be touched by the copy, and the process killed).
  const double physical =
    static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  const double wanted = static_cast<double>(count) * bytes;
  void* buffer = physical > 0 && wanted >= physical
    ? nullptr
    : std::malloc(static_cast<std::size_t>(count) * bytes);
  if (!buffer)
  {
    output->Initialize();
    vtkErrorMacro(<< "Cannot allocate the " << count << " samples ("
                  << static_cast<double>(count) * bytes / (1024.0 * 1024.0 * 1024.0)
                  << " GiB) of extent [" << ext[0] << ", " << ext[1] << "] x [" << ext[2] << ", "
                  << ext[3] << "] x [" << ext[4] << ", " << ext[5] << "] of grid '" << in.Selected
                  << "': ask for a smaller extent (e.g. read it in pieces, one per rank).");
    return 0;
  }
  vtkSmartPointer<vtkDataArray> scalars;
  if (in.IsDouble)
  {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetArray(static_cast<double*>(buffer), static_cast<vtkIdType>(count), 0,
      vtkAbstractArray::VTK_DATA_ARRAY_FREE);
    scalars = a;
  }
  else
  {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetArray(static_cast<float*>(buffer), static_cast<vtkIdType>(count), 0,
      vtkAbstractArray::VTK_DATA_ARRAY_FREE);
    scalars = a;
  }
  output->GetPointData()->SetScalars(scalars);
  scalars->SetName(in.Selected.c_str());
  const openvdb::CoordBBox box(
    openvdb::Coord(ext[0], ext[2], ext[4]), openvdb::Coord(ext[1], ext[3], ext[5]));
  try
  {
    const openvdb::GridBase::Ptr grid = in.Read(this->FileName, whole ? nullptr : &box);
    if (in.IsDouble)
    {
      Densify<openvdb::DoubleGrid>(grid, box, scalars->GetVoidPointer(0));
    }
    else
    {
      Densify<openvdb::FloatGrid>(grid, box, scalars->GetVoidPointer(0));
    }
  }
  catch (const ReadError& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.Message);
    return 0;
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< "Cannot read grid '" << in.Selected << "' of '" << this->FileName
                  << "': " << e.what());
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkPARCOpenVDBReader::RequestSparseData(vtkInformation* outInfo, const int ext[6],
  const int cubeSize[3], const int cubeExt[6], const vtkparc::OpacitySupport* load, int apron)
{
  Internals& in = *this->Internal;
  vtkImageData* output = vtkImageData::GetData(outInfo);
  output->GetPointData()->Initialize(); // no dense samples
  for (int a = 0; a < 3; ++a)
  {
    if (cubeExt[2 * a] > cubeExt[2 * a + 1] || cubeExt[2 * a] < ext[2 * a] ||
      cubeExt[2 * a + 1] > ext[2 * a + 1])
    {
      output->Initialize();
      vtkErrorMacro(<< "The cube extent asked for (" << cubeExt[0] << " " << cubeExt[1] << " "
                    << cubeExt[2] << " " << cubeExt[3] << " " << cubeExt[4] << " " << cubeExt[5]
                    << ") is empty or does not lie in the extent read (" << ext[0] << " " << ext[1]
                    << " " << ext[2] << " " << ext[3] << " " << ext[4] << " " << ext[5]
                    << ") of grid '" << in.Selected << "'.");
      return 0;
    }
  }
  const openvdb::CoordBBox cubeBox(openvdb::Coord(cubeExt[0], cubeExt[2], cubeExt[4]),
    openvdb::Coord(cubeExt[1], cubeExt[3], cubeExt[5]));
  const int cubeDims[3] = { cubeExt[1] - cubeExt[0] + 1, cubeExt[3] - cubeExt[2] + 1,
    cubeExt[5] - cubeExt[4] + 1 };
  const openvdb::CoordBBox box(
    openvdb::Coord(ext[0], ext[2], ext[4]), openvdb::Coord(ext[1], ext[3], ext[5]));
  bool whole = true;
  for (int a = 0; a < 6; ++a)
  {
    whole = whole && ext[a] == this->ActiveBoundingBox[a];
  }
  const int dims[3] = { ext[1] - ext[0] + 1, ext[3] - ext[2] + 1, ext[5] - ext[4] + 1 };
  vtkNew<vtkPARCSparseVolume> volume;
  try
  {
    const vtkparc::CubeLattice lattice = vtkparc::CubeLattice::FromCubeSize(cubeDims, cubeSize);
    const int brickCube[3] = { this->BrickCubeSize, this->BrickCubeSize, this->BrickCubeSize };
    const vtkparc::CubeLattice bricks = vtkparc::CubeLattice::FromCubeSize(dims, brickCube);
    // Clipped on read to the box (a rank's slab and ghost layer): only its bricks are built.
    // The tree a read without bricks kept is this one if nothing changed since.
    const std::pair<long long, long long> key = FileKey(this->FileName);
    openvdb::GridBase::Ptr grid;
    if (in.KeptGrid && in.KeptPath == this->FileName && in.KeptKey == key && key.first >= 0 &&
      in.KeptName == in.Selected && in.KeptBox == box)
    {
      grid = in.KeptGrid;
    }
    in.KeptGrid.reset();
    if (!grid)
    {
      grid = in.Read(this->FileName, whole ? nullptr : &box);
    }
    const auto& tree = AsGrid<openvdb::FloatGrid>(grid)->tree();
    vtkparc::ComputeSparseCubeRanges(tree, cubeBox, lattice, volume->Ranges);
    // An apron of 1 for gradients at the samples (0 when the consumer computes none: the
    // cube's own samples). Bricks for every varying cube (`load` null: edits of the transfer
    // function never read again), or for those whose samples meet `load` (the others are
    // transparent under the consumer's classification: NotLoaded).
    std::vector<std::uint8_t> flags;
    if (load)
    {
      vtkparc::CubeRanges brickRanges;
      vtkparc::ComputeSparseCubeRanges(tree, box, bricks, brickRanges);
      flags.resize(brickRanges.Minimum.size());
      for (std::size_t c = 0; c < flags.size(); ++c)
      {
        const double lo = brickRanges.Minimum[c], hi = brickRanges.Maximum[c];
        flags[c] = lo <= hi && load->Overlaps(lo, hi) ? 1 : 0;
      }
    }
    // The tree is not needed after the bricks (unless none are built: see below), so it is
    // released as they are built: the peak is the bricks, not the bricks and the tree.
    const bool keep = load && load->IsEmpty();
    vtkparc::BuildBrickStore(tree, box, bricks, apron, load ? &flags : nullptr, volume->Store,
      keep ? nullptr : &openvdb::gridPtrCast<openvdb::FloatGrid>(grid)->tree());
    volume->SetLoadedFor(load);
    if (keep)
    {
      // No bricks asked for: the consumer has not classified yet and asks for them next.
      in.KeptGrid = grid;
      in.KeptPath = this->FileName;
      in.KeptKey = key;
      in.KeptName = in.Selected;
      in.KeptBox = box;
    }
  }
  catch (const ReadError& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.Message);
    return 0;
  }
  catch (const std::bad_alloc&)
  {
    output->Initialize();
    vtkErrorMacro(<< "Cannot allocate the bricks of grid '" << in.Selected << "' over extent ["
                  << ext[0] << ", " << ext[1] << "] x [" << ext[2] << ", " << ext[3] << "] x ["
                  << ext[4] << ", " << ext[5] << "]: read it in pieces (one per rank).");
    return 0;
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< "Cannot read grid '" << in.Selected << "' of '" << this->FileName
                  << "' sparse: " << e.what());
    return 0;
  }
  // The finite range of the samples of the cube extent: the cubes' (NaN ignored, as
  // FiniteScalarRange does; an infinite value is no finite bound, so the ranges of cubes holding
  // one are not used).
  double range[2] = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  for (std::size_t c = 0; c < volume->Ranges.Minimum.size(); ++c)
  {
    const double lo = volume->Ranges.Minimum[c], hi = volume->Ranges.Maximum[c];
    if (std::isfinite(lo))
    {
      range[0] = std::min(range[0], lo);
    }
    if (std::isfinite(hi))
    {
      range[1] = std::max(range[1], hi);
    }
  }
  volume->SetExtent(const_cast<int*>(ext));
  volume->SetCubeExtent(const_cast<int*>(cubeExt));
  volume->SetScalarRange(range);
  volume->SetScalarName(in.Selected.c_str());
  vtkPARCSparseVolume::SetData(output, volume);
  return 1;
}

//------------------------------------------------------------------------------
vtkImageData* vtkPARCOpenVDBReader::ComputeSparseCubeRanges(
  int level, vtkPiecewiseFunction* opacity)
{
  Internals& in = *this->Internal;
  in.RangeImage = nullptr;
  this->UpdateInformation();
  if (in.Selected.empty())
  {
    return nullptr;
  }
  const int* bb = this->ActiveBoundingBox;
  const openvdb::CoordBBox box(
    openvdb::Coord(bb[0], bb[2], bb[4]), openvdb::Coord(bb[1], bb[3], bb[5]));
  const int dims[3] = { bb[1] - bb[0] + 1, bb[3] - bb[2] + 1, bb[5] - bb[4] + 1 };
  vtkparc::CubeRanges ranges;
  try
  {
    const vtkparc::CubeLattice lattice = vtkparc::CubeLattice::FromLevel(dims, level);
    const openvdb::GridBase::Ptr grid = in.Read(this->FileName, nullptr);
    if (in.IsDouble)
    {
      vtkparc::ComputeSparseCubeRanges(
        AsGrid<openvdb::DoubleGrid>(grid)->tree(), box, lattice, ranges);
    }
    else
    {
      vtkparc::ComputeSparseCubeRanges(
        AsGrid<openvdb::FloatGrid>(grid)->tree(), box, lattice, ranges);
    }
  }
  catch (const ReadError& e)
  {
    vtkErrorMacro(<< e.Message);
    return nullptr;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Cannot compute the cube ranges of grid '" << in.Selected
                  << "': " << e.what());
    return nullptr;
  }
  const vtkparc::CubeLattice& L = ranges.Lattice;
  vtkNew<vtkImageData> image;
  image->SetExtent(0, L.CubeDims[0] - 1, 0, L.CubeDims[1] - 1, 0, L.CubeDims[2] - 1);
  double origin[3], spacing[3];
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = in.Map.Origin[a] + bb[2 * a] * in.Map.Spacing[a];
    spacing[a] = L.CubeSize[a] * in.Map.Spacing[a];
  }
  image->SetOrigin(origin);
  image->SetSpacing(spacing);
  const vtkIdType n = static_cast<vtkIdType>(L.GetNumberOfCubes());
  vtkNew<vtkDoubleArray> mins, maxs;
  mins->SetName("CubeMinimum");
  maxs->SetName("CubeMaximum");
  mins->SetNumberOfValues(n);
  maxs->SetNumberOfValues(n);
  for (vtkIdType c = 0; c < n; ++c)
  {
    mins->SetValue(c, ranges.Minimum[c]);
    maxs->SetValue(c, ranges.Maximum[c]);
  }
  image->GetPointData()->AddArray(mins);
  image->GetPointData()->AddArray(maxs);
  if (opacity)
  {
    // The cube filter's classification (UseOpacityFunction): the same support, the same rule.
    std::vector<vtkparc::OpacityNode> nodes(opacity->GetSize());
    for (int i = 0; i < opacity->GetSize(); ++i)
    {
      double v[4];
      opacity->GetNodeValue(i, v);
      nodes[i] = { v[0], v[1], v[2], v[3] };
    }
    const vtkparc::OpacitySupport support =
      vtkparc::OpacitySupport::FromPiecewiseFunction(nodes, opacity->GetClamping() != 0);
    std::vector<std::uint8_t> nonEmpty;
    vtkparc::ClassifyCubes(ranges, support, nonEmpty);
    vtkNew<vtkUnsignedCharArray> flags;
    flags->SetName("NonEmpty");
    flags->SetNumberOfValues(n);
    for (vtkIdType c = 0; c < n; ++c)
    {
      flags->SetValue(c, nonEmpty[c]);
    }
    image->GetPointData()->SetScalars(flags);
  }
  in.RangeImage = image;
  return image;
}

//------------------------------------------------------------------------------
void vtkPARCOpenVDBReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "GridName: " << (this->GridName ? this->GridName : "(first scalar grid)") << "\n";
  os << indent << "SelectedGridName: "
     << (this->GetSelectedGridName() ? this->GetSelectedGridName() : "(none)") << "\n";
  os << indent << "NumberOfGrids: " << this->GetNumberOfGrids() << "\n";
  os << indent << "BackgroundValue: " << this->BackgroundValue << "\n";
  os << indent << "ActiveVoxelCount: " << this->ActiveVoxelCount << "\n";
  os << indent << "ActiveBoundingBox: " << this->ActiveBoundingBox[0] << " "
     << this->ActiveBoundingBox[1] << " " << this->ActiveBoundingBox[2] << " "
     << this->ActiveBoundingBox[3] << " " << this->ActiveBoundingBox[4] << " "
     << this->ActiveBoundingBox[5] << "\n";
  os << indent << "SparseOutput: " << this->SparseOutput << "\n";
  os << indent << "BrickCubeSize: " << this->BrickCubeSize << "\n";
}
