// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsBenchScenes.h"

#include "vdlsNumpyRandom.h"

#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPointData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vdls
{
namespace bench
{
namespace
{
constexpr double Pi = 3.141592653589793; // np.pi

// np.linspace(start, stop, num): arange(num) * ((stop - start) / (num - 1)) + start, the last
// value set to stop.
std::vector<double> Linspace(double start, double stop, int num)
{
  std::vector<double> t(num, start);
  if (num > 1)
  {
    const double step = (stop - start) / (num - 1);
    for (int i = 0; i < num; ++i)
    {
      t[i] = i * step + start;
    }
    t[num - 1] = stop;
  }
  return t;
}

// vdls.phantoms.to_image's layout: point scalars named "scalars", spacing 1, origin 0,
// extent from 0; the array is indexed [k][j][i], i fastest, as numpy's [k, j, i].
vtkSmartPointer<vtkImageData> NewImage(int nx, int ny, int nz, int vtkType)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(0, nx - 1, 0, ny - 1, 0, nz - 1);
  image->SetSpacing(1.0, 1.0, 1.0);
  image->SetOrigin(0.0, 0.0, 0.0);
  image->AllocateScalars(vtkType, 1);
  image->GetPointData()->GetScalars()->SetName("scalars");
  return image;
}

double Square(double v)
{
  return v * v; // numpy's x ** 2 on arrays is np.square
}

// BenchMappers._shading: linear interpolation, shaded, ambient 0.15, diffuse 0.8, specular
// 0.25, power 20.
vtkSmartPointer<vtkVolumeProperty> Shaded(vtkSmartPointer<vtkVolumeProperty> prop)
{
  prop->SetInterpolationTypeToLinear();
  prop->ShadeOn();
  prop->SetAmbient(0.15);
  prop->SetDiffuse(0.8);
  prop->SetSpecular(0.25);
  prop->SetSpecularPower(20.0);
  return prop;
}

struct ColorPoint
{
  double X, R, G, B;
};
struct OpacityPoint
{
  double X, A;
};

vtkSmartPointer<vtkVolumeProperty> PropertyOf(
  const std::vector<ColorPoint>& colors, const std::vector<OpacityPoint>& opacities)
{
  vtkNew<vtkColorTransferFunction> color;
  for (const auto& p : colors)
  {
    color->AddRGBPoint(p.X, p.R, p.G, p.B);
  }
  vtkNew<vtkPiecewiseFunction> opacity;
  for (const auto& p : opacities)
  {
    opacity->AddPoint(p.X, p.A);
  }
  auto prop = vtkSmartPointer<vtkVolumeProperty>::New();
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  return prop;
}

// vdls.presets.ct_transfer_functions(lo, hi): points at fixed fractions of the range.
vtkSmartPointer<vtkVolumeProperty> CTFunctions(double lo, double hi)
{
  auto at = [lo, hi](double f) { return lo + f * (hi - lo); };
  std::vector<ColorPoint> colors;
  for (const auto& p : std::vector<ColorPoint>{ { 0.0, 0, 0, 0 }, { 0.22, 0.55, 0.25, 0.15 },
         { 0.37, 0.9, 0.55, 0.45 }, { 0.65, 1.0, 0.85, 0.3 }, { 0.82, 1.0, 1.0, 0.95 },
         { 1.0, 1.0, 1.0, 1.0 } })
  {
    colors.push_back({ at(p.X), p.R, p.G, p.B });
  }
  std::vector<OpacityPoint> opacities;
  for (const auto& p : std::vector<OpacityPoint>{ { 0.0, 0.0 }, { 0.16, 0.0 }, { 0.22, 0.05 },
         { 0.35, 0.0 }, { 0.59, 0.0 }, { 0.65, 0.5 }, { 0.78, 0.15 }, { 0.82, 0.3 }, { 1.0, 0.3 } })
  {
    opacities.push_back({ at(p.X), p.A });
  }
  return PropertyOf(colors, opacities);
}

// vdls.presets.grey_ramp(lo, hi): R = G = B = alpha from 0 at lo to 1 at hi.
vtkSmartPointer<vtkVolumeProperty> GreyRamp(double lo, double hi)
{
  return PropertyOf({ { lo, 0, 0, 0 }, { hi, 1, 1, 1 } }, { { lo, 0.0 }, { hi, 1.0 } });
}

vtkSmartPointer<vtkVolumeProperty> CTProperty(double lo, double hi)
{
  return Shaded(CTFunctions(lo, hi));
}

// BenchMappers.ml_property: a thin shell around the 0.5 iso-value.
vtkSmartPointer<vtkVolumeProperty> MLProperty(double, double)
{
  return Shaded(
    PropertyOf({ { 0.0, 0.2, 0.3, 0.9 }, { 0.45, 0.3, 0.6, 1.0 }, { 0.5, 1.0, 0.85, 0.5 },
                 { 0.55, 1.0, 0.5, 0.2 }, { 1.0, 1.0, 0.2, 0.1 } },
      { { 0.0, 0.0 }, { 0.44, 0.0 }, { 0.5, 0.8 }, { 0.56, 0.0 }, { 1.0, 0.0 } }));
}

// BenchMappers.harmonic_property: diverging, |f| < 0.35 transparent.
vtkSmartPointer<vtkVolumeProperty> HarmonicProperty(double, double)
{
  return Shaded(
    PropertyOf({ { -1.0, 0.1, 0.25, 0.9 }, { -0.35, 0.6, 0.75, 1.0 }, { 0.0, 0.9, 0.9, 0.9 },
                 { 0.35, 1.0, 0.75, 0.5 }, { 1.0, 0.85, 0.25, 0.05 } },
      { { -1.0, 0.7 }, { -0.6, 0.5 }, { -0.35, 0.0 }, { 0.35, 0.0 }, { 0.6, 0.5 }, { 1.0, 0.7 } }));
}

// BenchMappers.blobs_property: faint halos, a dense warm core.
vtkSmartPointer<vtkVolumeProperty> BlobsProperty(double, double)
{
  return Shaded(
    PropertyOf({ { 0.0, 0.0, 0.0, 0.0 }, { 40.0, 0.2, 0.4, 0.9 }, { 120.0, 0.3, 0.9, 0.6 },
                 { 200.0, 1.0, 0.8, 0.2 }, { 255.0, 1.0, 0.3, 0.1 } },
      { { 0.0, 0.0 }, { 30.0, 0.0 }, { 60.0, 0.04 }, { 140.0, 0.15 }, { 200.0, 0.6 },
        { 255.0, 0.9 } }));
}

// vdls.scenes.make_property(image, blend, shade=False): the CT functions for composite and
// iso-surface (iso value at 60% of the range), the grey ramp for the others; unshaded.
vtkSmartPointer<vtkVolumeProperty> BlendProperty(const std::string& blend, double lo, double hi)
{
  const bool ct = blend == "composite" || blend == "isosurface";
  vtkSmartPointer<vtkVolumeProperty> prop = ct ? CTFunctions(lo, hi) : GreyRamp(lo, hi);
  prop->SetInterpolationTypeToLinear();
  if (blend == "isosurface")
  {
    prop->GetIsoSurfaceValues()->SetValue(0, lo + 0.6 * (hi - lo));
  }
  return prop;
}

// BenchMappers.clip_half: a tilted plane through the centre keeps the lower half.
void ClipHalf(vtkVolumeMapper* mapper, vtkImageData* image)
{
  double b[6];
  image->GetBounds(b);
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  plane->SetNormal(0.25, -1.0, 0.15);
  mapper->AddClippingPlane(plane);
}

// BenchMappers.crop_inverted_cross: VTK's inverted-cross cropping, planes at 30% and 70%.
void CropInvertedCross(vtkVolumeMapper* mapper, vtkImageData* image)
{
  double b[6];
  image->GetBounds(b);
  double planes[6];
  for (int a = 0; a < 3; ++a)
  {
    planes[2 * a] = b[2 * a] + 0.3 * (b[2 * a + 1] - b[2 * a]);
    planes[2 * a + 1] = b[2 * a] + 0.7 * (b[2 * a + 1] - b[2 * a]);
  }
  mapper->CroppingOn();
  mapper->SetCroppingRegionPlanes(planes);
  mapper->SetCroppingRegionFlagsToInvertedCross();
}

std::string CTName(int n, int nz)
{
  return "ct" + std::to_string(n) + (nz == n ? std::string() : "x" + std::to_string(nz));
}

Scene CTScene(int n, int nz)
{
  Scene s;
  s.Name = CTName(n, nz);
  s.Title = "CT phantom " + std::to_string(n) + "x" + std::to_string(n) + "x" + std::to_string(nz) +
    " uint8";
  s.Make = [n, nz]() { return CTHead(n, n, nz); };
  s.Property = CTProperty;
  return s;
}
}

vtkSmartPointer<vtkImageData> CTHead(int nx, int ny, int nz, unsigned seed, double noise)
{
  auto image = NewImage(nx, ny, nz, VTK_UNSIGNED_CHAR);
  auto* out = static_cast<unsigned char*>(image->GetScalarPointer());
  const std::vector<double> tx = Linspace(-1, 1, nx), ty = Linspace(-1, 1, ny),
                            tz = Linspace(-1, 1, nz);
  NumpyGenerator rng(seed);
  struct Lesion
  {
    double X, Y, Z, R2;
  };
  const std::array<Lesion, 2> lesions{ { { 0.35, -0.3, 0.2, std::pow(0.13, 2.0) },
    { -0.4, 0.25, -0.25, std::pow(0.09, 2.0) } } };
  const std::array<std::array<double, 2>, 2> tubes{ { { 0.15, 0.4 }, { -0.2, -0.45 } } };
  const double tube2 = std::pow(0.03, 2.0);
  std::size_t at = 0;
  for (int k = 0; k < nz; ++k)
  {
    const double z = tz[k];
    for (int j = 0; j < ny; ++j)
    {
      const double y = ty[j];
      for (int i = 0; i < nx; ++i, ++at)
      {
        const double x = tx[i];
        const double r = std::sqrt(Square(x / 0.82) + Square(y / 0.92) + Square(z / 0.86));
        double v = 0.0;
        if (r < 1.0)
        {
          v = 55.0; // skin / soft tissue
        }
        if (r < 0.93)
        {
          v = 210.0; // skull
        }
        const bool brain = r < 0.84;
        if (brain)
        {
          v = 95.0 + 8.0 * std::sin(9 * x) * std::cos(7 * y) * std::sin(5 * z);
        }
        const bool vent = (Square(x / 0.12) + Square((y - 0.05) / 0.35) + Square(z / 0.2)) < 1.0;
        if (vent && brain)
        {
          v = 60.0; // ventricles
        }
        for (const Lesion& l : lesions)
        {
          if ((Square(x - l.X) + Square(y - l.Y) + Square(z - l.Z)) < l.R2)
          {
            v = 165.0;
          }
        }
        for (const auto& t : tubes)
        {
          if ((Square(x - t[0]) + Square(y - t[1])) < tube2 && brain)
          {
            v = 180.0; // vessels along z
          }
        }
        // rng.normal(0, noise, shape) * (v > 0): drawn for every voxel, in numpy's order.
        const double n = rng.Normal(0.0, noise);
        if (v > 0)
        {
          v += n;
        }
        out[at] = static_cast<unsigned char>(std::min(255.0, std::max(0.0, v)));
      }
    }
  }
  return image;
}

// An n^3 float image of f(t[i], t[j], t[k]) over t = linspace(-1, 1, n), x fastest.
template <typename F>
vtkSmartPointer<vtkImageData> FloatGrid(int n, F&& f)
{
  auto image = NewImage(n, n, n, VTK_FLOAT);
  auto* out = static_cast<float*>(image->GetScalarPointer());
  const std::vector<double> t = Linspace(-1, 1, n);
  std::size_t at = 0;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i, ++at)
      {
        out[at] = static_cast<float>(f(t[i], t[j], t[k]));
      }
    }
  }
  return image;
}

vtkSmartPointer<vtkImageData> MarschnerLobb(int n, double fm, double alpha)
{
  // VTK's (i, j, k) holds the signal at x = t[i], y = t[k], z = t[j] (np.swapaxes(a, 0, 1)).
  return FloatGrid(n,
    [&](double x, double z, double y)
    {
      const double rho = std::cos(2 * Pi * fm * std::cos(Pi * std::sqrt(x * x + y * y) / 2));
      return (1 - std::sin(Pi * z / 2) + alpha * (1 + rho)) / (2 * (1 + alpha));
    });
}

vtkSmartPointer<vtkImageData> Harmonic(int n)
{
  return FloatGrid(n,
    [](double x, double y, double z)
    { return std::sin(2 * Pi * x) * std::sin(3 * Pi * y) * std::cos(2 * Pi * z); });
}

vtkSmartPointer<vtkImageData> Blobs(int n, int count, unsigned seed)
{
  NumpyGenerator rng(seed);
  struct Blob
  {
    double C[3], S;
  };
  std::vector<Blob> blobs(count);
  for (Blob& b : blobs)
  {
    for (double& c : b.C)
    {
      c = rng.Uniform(0.15 * n, 0.85 * n);
    }
    b.S = rng.Uniform(0.03 * n, 0.07 * n);
  }
  auto image = NewImage(n, n, n, VTK_UNSIGNED_CHAR);
  auto* out = static_cast<unsigned char*>(image->GetScalarPointer());
  std::size_t at = 0;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i, ++at)
      {
        double v = 0.0;
        for (const Blob& b : blobs)
        {
          const double d2 = Square(i - b.C[0]) + Square(j - b.C[1]) + Square(k - b.C[2]);
          v += std::exp(-d2 / (2 * b.S * b.S));
        }
        out[at] = static_cast<unsigned char>(255.0 * std::min(1.0, std::max(0.0, v)));
      }
    }
  }
  return image;
}

const std::vector<std::string>& BlendModes()
{
  static const std::vector<std::string> modes{ "composite", "maximum", "minimum", "average",
    "additive", "isosurface" };
  return modes;
}

bool SetBlendMode(vtkVolumeMapper* mapper, const std::string& blend)
{
  if (blend == "composite")
  {
    mapper->SetBlendModeToComposite();
  }
  else if (blend == "maximum")
  {
    mapper->SetBlendModeToMaximumIntensity();
  }
  else if (blend == "minimum")
  {
    mapper->SetBlendModeToMinimumIntensity();
  }
  else if (blend == "average")
  {
    mapper->SetBlendModeToAverageIntensity();
  }
  else if (blend == "additive")
  {
    mapper->SetBlendModeToAdditive();
  }
  else if (blend == "isosurface")
  {
    mapper->SetBlendModeToIsoSurface();
  }
  else
  {
    return false;
  }
  return true;
}

std::vector<Scene> SceneList(bool quick, bool scale)
{
  const int ctSmall = quick ? 64 : 128;
  const int ctBig = quick ? 128 : 256, ctBigZ = quick ? 112 : 225;
  const int blobsN = quick ? 64 : 128;
  const int harmN = quick ? 48 : 64;
  std::vector<Scene> out;

  Scene ml;
  ml.Name = "ml41";
  ml.Title = "Marschner-Lobb 41^3 float32";
  ml.Make = []() { return MarschnerLobb(41); };
  ml.Property = MLProperty;
  out.push_back(ml);

  Scene harm;
  harm.Name = "harmonic" + std::to_string(harmN);
  harm.Title = "harmonic " + std::to_string(harmN) + "^3 float32";
  harm.Make = [harmN]() { return Harmonic(harmN); };
  harm.Property = HarmonicProperty;
  out.push_back(harm);

  out.push_back(CTScene(ctSmall, ctSmall));
  out.push_back(CTScene(ctBig, ctBigZ));

  Scene clip = CTScene(ctSmall, ctSmall);
  clip.Name += "clip";
  clip.Title += ", a clipping plane";
  clip.Cut = ClipHalf;
  out.push_back(clip);

  Scene crop = CTScene(ctSmall, ctSmall);
  crop.Name += "crop";
  crop.Title += ", inverted-cross cropping";
  crop.Cut = CropInvertedCross;
  out.push_back(crop);

  Scene blobs;
  blobs.Name = "blobs" + std::to_string(blobsN);
  blobs.Title = "sparse blobs " + std::to_string(blobsN) + "^3 uint8";
  blobs.Make = [blobsN]() { return Blobs(blobsN); };
  blobs.Property = BlobsProperty;
  out.push_back(blobs);

  if (scale)
  {
    out.push_back(CTScene(512, 512));
  }

  for (const std::string& blend : BlendModes())
  {
    Scene s = CTScene(ctSmall, ctSmall);
    s.Name = "blend-" + blend;
    s.Title = "CT phantom " + std::to_string(ctSmall) + "^3 uint8, " + blend + ", unshaded";
    s.Blend = blend;
    s.Property = [blend](double lo, double hi) { return BlendProperty(blend, lo, hi); };
    if (blend == "minimum")
    {
      s.EmptyBecause = "over the whole box the air, transparent in the grey ramp, is every "
                       "ray's minimum";
    }
    out.push_back(s);
  }
  return out;
}

bool SceneByName(const std::string& name, Scene& scene)
{
  int n = 0, nz = 0;
  char extra = 0;
  if (std::sscanf(name.c_str(), "ct%dx%d%c", &n, &nz, &extra) == 2 ||
    (std::sscanf(name.c_str(), "ct%d%c", &n, &extra) == 1 && (nz = n) > 0))
  {
    if (n >= 2 && nz >= 2 && n <= 4096 && nz <= 4096 && CTName(n, nz) == name)
    {
      scene = CTScene(n, nz);
      return true;
    }
  }
  return false;
}

}
}
