// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSAccuracyTarget.h"

#include "vdlsErrorModel.h"
#include "vdlsVTKCompat.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <map>

vtkStandardNewMacro(vtkVDLSAccuracyTarget);

namespace
{
constexpr int GridRays = 20;    // rays along each side of the viewport
constexpr double PreCost = 1.3; // a pre-integrated sample against a point sample
constexpr double FinestVoxels = 0.125;
constexpr double CoarsestVoxels = 64.0;

// Trilinear reads of one-component scalars of type T, index space, clamped to the volume.
template <typename T>
struct Sampler
{
  const T* Data;
  int Dims[3];
  double Scale, Shift;

  double Voxel(int i, int j, int k) const
  {
    return static_cast<double>(
             Data[(static_cast<size_t>(k) * Dims[1] + j) * static_cast<size_t>(Dims[0]) + i]) *
      Scale +
      Shift;
  }
  double Value(const double p[3]) const
  {
    int i0[3], i1[3];
    double w[3];
    for (int a = 0; a < 3; ++a)
    {
      const double x = std::min(static_cast<double>(Dims[a] - 1), std::max(0.0, p[a]));
      i0[a] = std::min(Dims[a] - 1, static_cast<int>(x));
      i1[a] = std::min(Dims[a] - 1, i0[a] + 1);
      w[a] = x - i0[a];
    }
    double v = 0.0;
    for (int c = 0; c < 8; ++c)
    {
      const int i = c & 1 ? i1[0] : i0[0], j = c & 2 ? i1[1] : i0[1], k = c & 4 ? i1[2] : i0[2];
      const double weight =
        (c & 1 ? w[0] : 1 - w[0]) * (c & 2 ? w[1] : 1 - w[1]) * (c & 4 ? w[2] : 1 - w[2]);
      if (weight > 0.0)
      {
        v += weight * this->Voxel(i, j, k);
      }
    }
    return v;
  }
  void Gradient(const double p[3], double g[3]) const
  {
    for (int a = 0; a < 3; ++a)
    {
      double q[3] = { p[0], p[1], p[2] }, r[3] = { p[0], p[1], p[2] };
      q[a] += 1.0;
      r[a] -= 1.0;
      g[a] = 0.5 * (this->Value(q) - this->Value(r));
    }
  }
};

// The model of the scene: classification, shading, the view's rays.
bool BuildModel(const vtkVDLSAccuracyTarget::Scene& s, vdls::ErrorModel& model)
{
  vtkVolumeProperty* prop = s.Property;
  vtkPiecewiseFunction* opacity = prop->GetScalarOpacity(0);
  if (!s.Scalars || s.Scalars->GetNumberOfComponents() != 1 || !opacity || !s.Rays)
  {
    return false;
  }
  // The functions sampled over the data's range (data units), 1024 entries.
  double range[2];
  s.Scalars->GetRange(range, 0);
  model.Lo = range[0] * s.ValueScale[0] + s.ValueScale[1];
  model.Hi = range[1] * s.ValueScale[0] + s.ValueScale[1];
  if (model.Lo > model.Hi)
  {
    std::swap(model.Lo, model.Hi);
  }
  const int entries = 1024;
  model.Rgba.resize(4 * entries);
  vtkColorTransferFunction* color =
    prop->GetColorChannels(0) == 3 ? prop->GetRGBTransferFunction(0) : nullptr;
  vtkPiecewiseFunction* gray =
    prop->GetColorChannels(0) == 1 ? prop->GetGrayTransferFunction(0) : nullptr;
  for (int e = 0; e < entries; ++e)
  {
    const double x = model.Lo + (model.Hi - model.Lo) * e / (entries - 1.0);
    double rgb[3] = { 1, 1, 1 };
    if (color)
    {
      color->GetColor(x, rgb);
    }
    else if (gray)
    {
      rgb[0] = rgb[1] = rgb[2] = vdls::PiecewiseValue(gray, x);
    }
    for (int c = 0; c < 3; ++c)
    {
      model.Rgba[4 * e + c] = rgb[c];
    }
    model.Rgba[4 * e + 3] = std::min(1.0, std::max(0.0, vdls::PiecewiseValue(opacity, x)));
  }
  model.UnitDistance = std::max(1e-30, prop->GetScalarOpacityUnitDistance(0));
  model.Shade = prop->GetShade(0) != 0;
  model.Ambient = prop->GetAmbient(0);
  model.Diffuse = prop->GetDiffuse(0);
  model.Specular = prop->GetSpecular(0);
  model.SpecularPower = prop->GetSpecularPower(0);
  const glm::dmat3 toWorldNormal = glm::transpose(glm::inverse(s.Rays->IndexToWorldLinear));
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      model.GradientToWorld[3 * r + c] = toWorldNormal[c][r]; // glm: [column][row]
    }
  }
  for (int c = 0; c < 3; ++c)
  {
    model.Background[c] = s.Background[c];
  }
  // The view's ray through pixel (x, y) (its centre at x + 0.5), near to far plane, clipped
  // to the box (slab test).
  const vdls::RayFrame* frame = s.Rays;
  const vdls::Box box = s.Box;
  const double width = s.Width, height = s.Height;
  model.RayAt = [frame, box, width, height](double x, double y)
  {
    const glm::dvec2 ndc((x + 0.5) / width * 2.0 - 1.0, (y + 0.5) / height * 2.0 - 1.0);
    const glm::dvec4 a4 = frame->ClipToIndex * glm::dvec4(ndc, -1.0, 1.0);
    const glm::dvec4 b4 = frame->ClipToIndex * glm::dvec4(ndc, 1.0, 1.0);
    const glm::dvec3 a = glm::dvec3(a4) / a4.w, b = glm::dvec3(b4) / b4.w;
    const glm::dvec3 d = b - a;
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 3; ++k)
    {
      if (d[k] == 0.0)
      {
        if (a[k] < box[2 * k] || a[k] > box[2 * k + 1])
        {
          t1 = -1.0;
        }
        continue;
      }
      double u = (box[2 * k] - a[k]) / d[k], v = (box[2 * k + 1] - a[k]) / d[k];
      if (u > v)
      {
        std::swap(u, v);
      }
      t0 = std::max(t0, u);
      t1 = std::min(t1, v);
    }
    vdls::ErrorModel::Ray ray;
    const double length = glm::length(d);
    if (t1 > t0 && length > 0.0)
    {
      const glm::dvec3 dir = d / length, entry = a + t0 * d;
      for (int k = 0; k < 3; ++k)
      {
        ray.Entry[k] = entry[k];
        ray.Dir[k] = dir[k];
      }
      ray.Length = (t1 - t0) * length;
      ray.WorldPerIndex = glm::length(frame->IndexToWorldLinear * dir);
    }
    return ray;
  };
  // The error rays: a GridRays^2 grid of pixel centres.
  model.Rays.clear();
  for (int y = 0; y < GridRays; ++y)
  {
    for (int x = 0; x < GridRays; ++x)
    {
      model.Rays.push_back(
        model.RayAt((x + 0.5) / GridRays * width - 0.5, (y + 0.5) / GridRays * height - 0.5));
    }
  }
  return true;
}

template <typename T, typename F>
void RunWith(const vtkVDLSAccuracyTarget::Scene& s, F& f)
{
  const Sampler<T> sampler{ static_cast<const T*>(s.Scalars->GetVoidPointer(0)),
    { s.Dims[0], s.Dims[1], s.Dims[2] }, s.ValueScale[0], s.ValueScale[1] };
  f(sampler);
}

// Runs f(sampler) with the sampler of the scene's scalar type.
template <typename F>
bool WithSampler(const vtkVDLSAccuracyTarget::Scene& s, F&& f)
{
  switch (s.Scalars->GetDataType())
  {
    vtkTemplateMacro(RunWith<VTK_TT>(s, f));
    default:
      return false;
  }
  return true;
}
}

bool vtkVDLSAccuracyTarget::Choose(const Scene& scene, double target, Choice& choice)
{
  vdls::ErrorModel model;
  if (!BuildModel(scene, model))
  {
    return false;
  }
  return WithSampler(scene,
    [&](const auto& sampler)
    {
      model.Converge(sampler);
      const double lo = FinestVoxels * scene.MeanSpacing, hi = CoarsestVoxels * scene.MeanSpacing;
      double bestCost = VTK_DOUBLE_MAX;
      auto consider = [&](double d, bool pre, double psnr)
      {
        const bool reaches = psnr >= target;
        const double cost = (pre ? PreCost : 1.0) / d; // samples per ray
        if ((reaches && (!choice.Reached || cost < bestCost)) ||
          (!reaches && !choice.Reached && psnr > choice.EstimatedPSNR))
        {
          choice.Reached = reaches;
          bestCost = cost;
          choice.SampleDistance = d;
          choice.PreIntegration = pre;
          choice.EstimatedPSNR = psnr;
        }
      };
      // The largest sample distance that reaches the target, point and pre-integrated.
      choice.EstimatedPSNR = -VTK_DOUBLE_MAX;
      for (const bool pre : { false, true })
      {
        double psnr = 0.0;
        const double d = vdls::ErrorModel::Largest(
          [&](double x) { return model.Estimate(sampler, x, pre); }, target, lo, hi, psnr);
        consider(d, pre, psnr);
      }
    });
}

void vtkVDLSAccuracyTarget::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
