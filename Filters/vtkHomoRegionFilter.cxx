// SPDX-License-Identifier: BSD-3-Clause
#include "vtkHomoRegionFilter.h"

#include "vdlsHomoRegionSlabs.h"
#include "vdlsHomoRegions.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <thread>

vtkStandardNewMacro(vtkHomoRegionFilter);

namespace
{
bool ToScalarKind(int vtkType, vdls::ScalarKind& kind)
{
  switch (vtkType)
  {
    case VTK_CHAR:
#if VTK_TYPE_CHAR_IS_SIGNED
      kind = vdls::ScalarKind::Int8;
#else
      kind = vdls::ScalarKind::UInt8;
#endif
      return true;
    case VTK_SIGNED_CHAR:
      kind = vdls::ScalarKind::Int8;
      return true;
    case VTK_UNSIGNED_CHAR:
      kind = vdls::ScalarKind::UInt8;
      return true;
    case VTK_SHORT:
      kind = vdls::ScalarKind::Int16;
      return true;
    case VTK_UNSIGNED_SHORT:
      kind = vdls::ScalarKind::UInt16;
      return true;
    case VTK_INT:
      kind = vdls::ScalarKind::Int32;
      return true;
    case VTK_UNSIGNED_INT:
      kind = vdls::ScalarKind::UInt32;
      return true;
    case VTK_LONG:
      kind = sizeof(long) == 8 ? vdls::ScalarKind::Int64 : vdls::ScalarKind::Int32;
      return true;
    case VTK_UNSIGNED_LONG:
      kind = sizeof(long) == 8 ? vdls::ScalarKind::UInt64 : vdls::ScalarKind::UInt32;
      return true;
    case VTK_LONG_LONG:
    case VTK_ID_TYPE:
      kind = vdls::ScalarKind::Int64;
      return true;
    case VTK_UNSIGNED_LONG_LONG:
      kind = vdls::ScalarKind::UInt64;
      return true;
    case VTK_FLOAT:
      kind = vdls::ScalarKind::Float32;
      return true;
    case VTK_DOUBLE:
      kind = vdls::ScalarKind::Float64;
      return true;
    default:
      return false;
  }
}

// World-space corners of an inclusive index extent, honouring origin, spacing and direction.
// World bounds of an inclusive index extent under the affine index-to-physical map `m`
// (row-major 4x4: origin, spacing and direction): the centre maps to the centre, and the
// half-size to |linear part| x half-size.
void ExtentBounds(const double m[16], const std::array<int, 6>& e, double bounds[6])
{
  const double c[3] = { 0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0.5 * (e[4] + e[5]) };
  const double h[3] = { 0.5 * (e[1] - e[0]), 0.5 * (e[3] - e[2]), 0.5 * (e[5] - e[4]) };
  for (int a = 0; a < 3; ++a)
  {
    const double* row = m + 4 * a;
    const double center = row[0] * c[0] + row[1] * c[1] + row[2] * c[2] + row[3];
    const double half = std::abs(row[0]) * h[0] + std::abs(row[1]) * h[1] + std::abs(row[2]) * h[2];
    bounds[2 * a] = center - half;
    bounds[2 * a + 1] = center + half;
  }
}

void AppendBox(
  vtkImageData* image, const std::array<int, 6>& e, vtkPoints* points, vtkCellArray* quads)
{
  const vtkIdType base = points->GetNumberOfPoints();
  for (int c = 0; c < 8; ++c)
  {
    double ijk[3] = { double(e[c & 1]), double(e[2 + ((c >> 1) & 1)]), double(e[4 + (c >> 2)]) };
    double xyz[3];
    image->TransformContinuousIndexToPhysicalPoint(ijk, xyz);
    points->InsertNextPoint(xyz);
  }
  // Corner c has bit 0 = i1, bit 1 = j1, bit 2 = k1.
  static const vtkIdType faces[6][4] = { { 0, 4, 6, 2 }, { 1, 3, 7, 5 }, { 0, 1, 5, 4 },
    { 2, 6, 7, 3 }, { 0, 2, 3, 1 }, { 4, 5, 7, 6 } };
  for (const auto& f : faces)
  {
    const vtkIdType ids[4] = { base + f[0], base + f[1], base + f[2], base + f[3] };
    quads->InsertNextCell(4, ids);
  }
}
}

vtkHomoRegionFilter::vtkHomoRegionFilter()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
}

vtkHomoRegionFilter::~vtkHomoRegionFilter() = default;

vtkPolyData* vtkHomoRegionFilter::GetOutput(int port)
{
  return vtkPolyData::SafeDownCast(this->GetOutputDataObject(port));
}

int vtkHomoRegionFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkHomoRegionFilter::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
  return 1;
}

int vtkHomoRegionFilter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector*)
{
  return 1;
}

int vtkHomoRegionFilter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Regions are global: the whole extent is needed.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  }
  return 1;
}

bool vtkHomoRegionFilter::CheckRegionInput(
  vtkImageData* input, vtkDataArray*& scalars, vdls::ScalarKind& kind)
{
  scalars = nullptr;
  int dims[3];
  input->GetDimensions(dims);
  if (input->GetNumberOfPoints() <= 0 || dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
  {
    vtkErrorMacro("Input image is empty.");
    return false;
  }
  // The extent's number of points in double: vtkIdType's product wraps for absurd extents
  // (a damaged header), and a wrapped count could match a small array; 2^46 points at most.
  const int* extent = input->GetExtent();
  const double points = static_cast<double>(dims[0]) * dims[1] * dims[2];
  if (points != static_cast<double>(input->GetNumberOfPoints()) || points > 70368744177664.0)
  {
    vtkErrorMacro("Input extent ("
      << extent[0] << " " << extent[1] << " " << extent[2] << " " << extent[3] << " " << extent[4]
      << " " << extent[5] << ") declares " << points << " points, more than an image can hold.");
    return false;
  }
  vtkDataArray* array = input->GetPointData()->GetScalars();
  if (!array)
  {
    vtkErrorMacro("Input has no point scalars (cell scalars are not supported).");
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro("Input scalars have " << array->GetNumberOfComponents()
                                        << " components; exactly one is required.");
    return false;
  }
  if (array->GetNumberOfTuples() != input->GetNumberOfPoints())
  {
    vtkErrorMacro("Input scalars have "
      << array->GetNumberOfTuples() << " tuples for the " << input->GetNumberOfPoints()
      << " points of the extent (" << extent[0] << " " << extent[1] << " " << extent[2] << " "
      << extent[3] << " " << extent[4] << " " << extent[5] << ").");
    return false;
  }
  if (!ToScalarKind(array->GetDataType(), kind))
  {
    vtkErrorMacro("Unsupported scalar type " << array->GetDataTypeAsString() << ".");
    return false;
  }
  if (!array->HasStandardMemoryLayout() ||
    array->GetNumberOfValues() != array->GetNumberOfTuples() || !array->GetVoidPointer(0))
  {
    vtkErrorMacro("Unsupported scalar type " << array->GetDataTypeAsString()
                                             << ": the array does not hold one contiguous "
                                                "value per point.");
    return false;
  }
  scalars = array;
  return true;
}

vdls::HomoRegionOptions vtkHomoRegionFilter::GetRegionOptions()
{
  vdls::HomoRegionOptions options;
  options.NumberOfBuckets = this->NumberOfBuckets;
  options.UseBucketRange = this->UseBucketRange;
  options.ForceRangeBuckets = this->UseBucketRange;
  options.BucketRange = { { this->BucketRange[0], this->BucketRange[1] } };
  options.Progress = [this](double f) { this->UpdateProgress(0.9 * f); };
  options.Abort = [this]() { return this->GetAbortExecute() != 0; };
  return options;
}

std::unique_ptr<vdls::HomoRegionSet> vtkHomoRegionFilter::ComputeRegions(vtkImageData* input)
{
  vtkDataArray* scalars = nullptr;
  vdls::ScalarKind kind;
  if (!this->CheckRegionInput(input, scalars, kind))
  {
    return nullptr;
  }
  int dims[3];
  input->GetDimensions(dims);
  const int* extent = input->GetExtent();
  const int origin[3] = { extent[0], extent[2], extent[4] };
  int threads = this->NumberOfThreads;
  if (threads <= 0)
  {
    // VTK's default SMP backend is Sequential (one thread): then one thread per core.
    const bool sequential = std::string(vtkSMPTools::GetBackend()) == "Sequential";
    threads = sequential ? static_cast<int>(std::thread::hardware_concurrency())
                         : vtkSMPTools::GetEstimatedNumberOfThreads();
  }
  return std::make_unique<vdls::HomoRegionSet>(vdls::ComputeHomoRegionsInSlabs(
    kind, scalars->GetVoidPointer(0), dims, origin, this->GetRegionOptions(), threads));
}

std::unique_ptr<vdls::BrickRegionSet> vtkHomoRegionFilter::ComputeBrickRegions(
  vtkImageData* input, int brickSize)
{
  vtkDataArray* scalars = nullptr;
  vdls::ScalarKind kind;
  if (!input || !this->CheckRegionInput(input, scalars, kind))
  {
    return nullptr;
  }
  int dims[3];
  input->GetDimensions(dims);
  const int* extent = input->GetExtent();
  const int origin[3] = { extent[0], extent[2], extent[4] };
  return std::make_unique<vdls::BrickRegionSet>(vdls::ComputeBrickRegions(
    kind, scalars->GetVoidPointer(0), dims, origin, brickSize, this->GetRegionOptions()));
}

int vtkHomoRegionFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->Regions.reset();
  this->NumberOfOutputRegions = 0;
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (!input || !output)
  {
    vtkErrorMacro("Input must be vtkImageData.");
    return 0;
  }
  std::unique_ptr<vdls::HomoRegionSet> regions = this->ComputeRegions(input);
  if (!regions)
  {
    return 0;
  }
  if (regions->Status == vdls::HomoRegionStatus::InvalidInput)
  {
    vtkErrorMacro("Homo-regions: " << regions->ErrorMessage);
    return 0;
  }
  if (regions->Status == vdls::HomoRegionStatus::Aborted)
  {
    return 1;
  }

  const vdls::HomoRegionSet bucketBoxes =
    this->OutputMode == BUCKETS ? vdls::ComputeBucketBoxes(*regions) : vdls::HomoRegionSet();
  const vdls::HomoRegionSet& out = this->OutputMode == BUCKETS ? bucketBoxes : *regions;
  const vtkIdType n = static_cast<vtkIdType>(out.GetNumberOfRegions());

  if (this->GenerateFieldData)
  {
    vtkNew<vtkIntArray> extentArray;
    extentArray->SetName("RegionExtent");
    extentArray->SetNumberOfComponents(6);
    extentArray->SetNumberOfTuples(n);
    vtkNew<vtkDoubleArray> boundsArray;
    boundsArray->SetName("RegionBounds");
    boundsArray->SetNumberOfComponents(6);
    boundsArray->SetNumberOfTuples(n);
    vtkNew<vtkIntArray> bucketArray;
    bucketArray->SetName("RegionBucket");
    bucketArray->SetNumberOfTuples(n);
    vtkNew<vtkIdTypeArray> countArray;
    countArray->SetName("RegionVoxelCount");
    countArray->SetNumberOfTuples(n);
    vtkNew<vtkDoubleArray> rangeArray;
    rangeArray->SetName("RegionValueRange");
    rangeArray->SetNumberOfComponents(2);
    rangeArray->SetNumberOfTuples(n);
    // Millions of regions on noisy data: fill the arrays through their raw pointers.
    const double* indexToPhysical = &input->GetIndexToPhysicalMatrix()->Element[0][0];
    int* extentPtr = extentArray->WritePointer(0, 6 * n);
    double* boundsPtr = boundsArray->WritePointer(0, 6 * n);
    int* bucketPtr = bucketArray->WritePointer(0, n);
    vtkIdType* countPtr = countArray->WritePointer(0, n);
    double* rangePtr = rangeArray->WritePointer(0, 2 * n);
    for (vtkIdType r = 0; r < n; ++r)
    {
      const auto& e = out.Extent[r];
      std::copy(e.begin(), e.end(), extentPtr + 6 * r);
      ExtentBounds(indexToPhysical, e, boundsPtr + 6 * r);
      bucketPtr[r] = out.Bucket[r];
      countPtr[r] = static_cast<vtkIdType>(out.VoxelCount[r]);
      rangePtr[2 * r] = out.ValueRange[r][0];
      rangePtr[2 * r + 1] = out.ValueRange[r][1];
    }
    vtkFieldData* fd = output->GetFieldData();
    fd->AddArray(extentArray);
    fd->AddArray(boundsArray);
    fd->AddArray(bucketArray);
    fd->AddArray(countArray);
    fd->AddArray(rangeArray);
  }
  this->UpdateProgress(0.95);

  if (this->GenerateGeometry)
  {
    std::vector<vtkIdType> chosen;
    for (vtkIdType r = 0; r < n; ++r)
    {
      if (out.VoxelCount[r] >= this->MinimumGeometryVoxelCount)
      {
        chosen.push_back(r);
      }
    }
    const vtkIdType cap = this->MaximumNumberOfGeometryBoxes;
    if (cap > 0 && static_cast<vtkIdType>(chosen.size()) > cap)
    {
      std::stable_sort(chosen.begin(), chosen.end(),
        [&out](vtkIdType a, vtkIdType b) { return out.VoxelCount[a] > out.VoxelCount[b]; });
      vtkWarningMacro("Geometry for the " << cap << " largest of " << chosen.size()
                                          << " regions only (MaximumNumberOfGeometryBoxes); "
                                             "field data lists all "
                                          << n << ".");
      chosen.resize(cap);
      std::sort(chosen.begin(), chosen.end());
    }
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->Allocate(8 * static_cast<vtkIdType>(chosen.size()));
    vtkNew<vtkCellArray> quads;
    quads->AllocateEstimate(6 * static_cast<vtkIdType>(chosen.size()), 4);
    vtkNew<vtkIdTypeArray> regionId;
    regionId->SetName("RegionId");
    regionId->SetNumberOfTuples(6 * static_cast<vtkIdType>(chosen.size()));
    vtkIdType cell = 0;
    for (vtkIdType r : chosen)
    {
      AppendBox(input, out.Extent[r], points, quads);
      for (int f = 0; f < 6; ++f)
      {
        regionId->SetValue(cell++, r);
      }
    }
    output->SetPoints(points);
    output->SetPolys(quads);
    output->GetCellData()->AddArray(regionId);
  }
  this->Regions = std::move(regions);
  this->NumberOfOutputRegions = n;
  this->UpdateProgress(1.0);
  return 1;
}

int vtkHomoRegionFilter::ComputeVisibleBoxes(
  vtkPiecewiseFunction* opacity, int budget, vtkIntArray* extents)
{
  if (!this->Regions)
  {
    vtkErrorMacro("ComputeVisibleBoxes() needs a successful Update() first.");
    return -1;
  }
  if (!extents)
  {
    vtkErrorMacro("ComputeVisibleBoxes() needs an output array.");
    return -1;
  }
  std::vector<std::uint8_t> visible;
  if (opacity)
  {
    visible = vdls::ComputeVisibleRegions(
      *this->Regions, [opacity](double v) { return opacity->GetValue(v); });
  }
  else
  {
    visible.assign(this->Regions->GetNumberOfRegions(), 1);
  }
  const vdls::VisibleBoxSet boxes =
    vdls::ComputeVisibleBoxes(*this->Regions, visible, std::max(1, budget));
  extents->SetNumberOfComponents(6);
  extents->SetNumberOfTuples(static_cast<vtkIdType>(boxes.Boxes.size()));
  for (size_t b = 0; b < boxes.Boxes.size(); ++b)
  {
    for (int c = 0; c < 6; ++c)
    {
      extents->SetTypedComponent(static_cast<vtkIdType>(b), c, boxes.Boxes[b][c]);
    }
  }
  this->LastCoveredVoxels = static_cast<vtkIdType>(boxes.CoveredVoxels);
  this->LastVisibleVoxels = static_cast<vtkIdType>(boxes.VisibleVoxels);
  return static_cast<int>(boxes.Boxes.size());
}

void vtkHomoRegionFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "OutputMode: " << (this->OutputMode == BUCKETS ? "Buckets" : "Regions") << "\n";
  os << indent << "NumberOfBuckets: " << this->NumberOfBuckets << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "BucketRange: " << this->BucketRange[0] << ", " << this->BucketRange[1] << "\n";
  os << indent << "UseBucketRange: " << this->UseBucketRange << "\n";
  os << indent << "GenerateGeometry: " << this->GenerateGeometry << "\n";
  os << indent << "GenerateFieldData: " << this->GenerateFieldData << "\n";
  os << indent << "MinimumGeometryVoxelCount: " << this->MinimumGeometryVoxelCount << "\n";
  os << indent << "MaximumNumberOfGeometryBoxes: " << this->MaximumNumberOfGeometryBoxes << "\n";
  os << indent << "NumberOfRegions: " << this->GetNumberOfRegions() << "\n";
}
