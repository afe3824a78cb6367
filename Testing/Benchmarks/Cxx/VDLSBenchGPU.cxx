// SPDX-License-Identifier: BSD-3-Clause
// vdls-bench-gpu: vtkVDLSVolumeMapper beside vtkOpenGLGPUVolumeRayCastMapper on the scenes of
// Testing/Benchmarks/BenchMappers.py, generated in C++ (vdlsBenchScenes.h), in one stand-alone
// executable that needs neither Python nor ParaView: what scripts/pack-gpu-bench.sh packs to
// run on a machine with a real GPU.
//
//   vdls-bench-gpu [--quick] [--size WxH] [--frames N] [--scenes a,b] [--scale] ...
//
// For every scene: one offscreen window per mapper (X11: under Xvfb, or any X server), the
// same volume, transfer functions and camera, the same sample distance (half a voxel;
// AutoAdjustSampleDistances off; VTK's mapper unjittered at image sample distance 1, VDLS
// with its defaults, as BenchMappers.py sets them). A warm-up frame (the first frame: upload
// and set-up), then N timed frames on a camera turning around the volume, the two mappers in
// turn (the order alternating), each frame Render() plus glFinish (WaitForCompletion). VDLS
// computes its space-leaping regions on a worker thread: before the timed frames it is drawn
// (untimed) until its hull is in use, at most --settle-s seconds, so that short frames on a
// fast GPU do not all fall before the regions are ready. The PSNR compares the two mappers'
// pictures (8-bit RGB, whole window) over the timed frames.
//
// stdout: a Markdown report (the OpenGL vendor, renderer and version first) with one table;
// stderr: progress and every frame's milliseconds. Exit status 1 on a VTK error, a blank
// picture (but where the scene is empty by design: the minimum intensity over the whole box)
// or a bad option; 3 when a PSNR is below --min-psnr; 4 when __GLX_VENDOR_LIBRARY_NAME asks
// for a vendor (nvidia) but Mesa renders (glvnd fell back to the X server's vendor).
#include "vdlsBenchScenes.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLGPUVolumeRayCastMapper.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVDLSVolumeMapper.h"
#include "vtkVersion.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWindowToImageFilter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using vdls::bench::Scene;

constexpr double Background[3] = { 0.1, 0.1, 0.15 };

int Errors = 0;
int Warnings = 0;

void CountMessage(vtkObject*, unsigned long event, void*, void*)
{
  if (event == vtkCommand::ErrorEvent)
  {
    ++Errors;
  }
  else
  {
    ++Warnings;
  }
}

void Log(const char* format, ...) __attribute__((format(printf, 1, 2)));
void Log(const char* format, ...)
{
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Options
{
  int Width = 0, Height = 0;
  int Frames = -1;
  double SampleDistance = 0.5; // voxels
  bool Quick = false;
  bool Scale = false;
  double SettleSeconds = 30.0;
  double MinPSNR = -1.0;
  std::vector<std::string> Scenes;
  std::string DumpDir;
  bool List = false;
};

void Usage(FILE* to)
{
  std::fprintf(to,
    "usage: vdls-bench-gpu [options]\n"
    "  --size WxH | N       window size in pixels (default 512x512; 160 with --quick)\n"
    "  --frames N           timed frames per scene after a warm-up (default 5; 2 with --quick)\n"
    "  --quick              BenchMappers.py's --quick volumes (ct64, ...), 160x160, 2 frames\n"
    "  --scenes a,b,...     scene name prefixes (ml41, harmonic, ct, blobs, blend), or ctN /\n"
    "                       ctNxM for an N^3 / NxNxM CT phantom (default: every scene)\n"
    "  --scale              add the 512^3 CT phantom (ct512)\n"
    "  --sample-distance V  sample distance in voxels for both mappers (default 0.5)\n"
    "  --settle-s S         at most S seconds for VDLS's space-leaping hull before timing\n"
    "                       (default 30; 0: do not wait)\n"
    "  --min-psnr DB        exit status 3 if a scene's PSNR VDLS vs VTK is below DB\n"
    "  --list               print the scene names and exit\n"
    "  --dump-volumes DIR   write each scene's volume as DIR/<scene>.raw and exit\n");
}

bool ParseSize(const std::string& text, int& w, int& h)
{
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) == 3 && (x == 'x' || x == 'X'))
  {
    return w > 0 && h > 0;
  }
  if (std::sscanf(text.c_str(), "%d%c", &w, &extra) == 1)
  {
    h = w;
    return w > 0;
  }
  return false;
}

bool ParseOptions(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char*
    {
      if (i + 1 >= argc)
      {
        Log("vdls-bench-gpu: %s needs a value", name);
        return nullptr;
      }
      return argv[++i];
    };
    const char* v = nullptr;
    if (a == "--help" || a == "-h")
    {
      Usage(stdout);
      std::exit(0);
    }
    else if (a == "--quick")
    {
      o.Quick = true;
    }
    else if (a == "--scale")
    {
      o.Scale = true;
    }
    else if (a == "--list")
    {
      o.List = true;
    }
    else if (a == "--size")
    {
      if (!(v = value("--size")) || !ParseSize(v, o.Width, o.Height))
      {
        Log("vdls-bench-gpu: --size takes WxH or N");
        return false;
      }
    }
    else if (a == "--frames")
    {
      if (!(v = value("--frames")) || (o.Frames = std::atoi(v)) < 1)
      {
        Log("vdls-bench-gpu: --frames takes a positive number");
        return false;
      }
    }
    else if (a == "--sample-distance")
    {
      if (!(v = value("--sample-distance")) || (o.SampleDistance = std::atof(v)) <= 0)
      {
        Log("vdls-bench-gpu: --sample-distance takes a positive number of voxels");
        return false;
      }
    }
    else if (a == "--settle-s")
    {
      if (!(v = value("--settle-s")))
      {
        return false;
      }
      o.SettleSeconds = std::atof(v);
    }
    else if (a == "--min-psnr")
    {
      if (!(v = value("--min-psnr")))
      {
        return false;
      }
      o.MinPSNR = std::atof(v);
    }
    else if (a == "--scenes")
    {
      if (!(v = value("--scenes")))
      {
        return false;
      }
      std::stringstream list(v);
      std::string name;
      while (std::getline(list, name, ','))
      {
        if (!name.empty())
        {
          o.Scenes.push_back(name);
        }
      }
    }
    else if (a == "--dump-volumes")
    {
      if (!(v = value("--dump-volumes")))
      {
        return false;
      }
      o.DumpDir = v;
    }
    else
    {
      Log("vdls-bench-gpu: unknown option %s", a.c_str());
      Usage(stderr);
      return false;
    }
  }
  if (o.Width == 0)
  {
    o.Width = o.Height = o.Quick ? 160 : 512;
  }
  if (o.Frames < 0)
  {
    o.Frames = o.Quick ? 2 : 5;
  }
  return true;
}

// The scenes a run draws: the list filtered by name prefix, then ctN / ctNxM names not in it.
bool SelectScenes(const Options& o, std::vector<Scene>& out)
{
  const std::vector<Scene> all = vdls::bench::SceneList(o.Quick, o.Scale);
  if (o.Scenes.empty())
  {
    out = all;
    return true;
  }
  for (const Scene& s : all)
  {
    for (const std::string& w : o.Scenes)
    {
      if (s.Name.rfind(w, 0) == 0)
      {
        out.push_back(s);
        break;
      }
    }
  }
  for (const std::string& w : o.Scenes)
  {
    const bool listed =
      std::any_of(all.begin(), all.end(), [&w](const Scene& s) { return s.Name.rfind(w, 0) == 0; });
    if (listed)
    {
      continue;
    }
    Scene extra;
    if (!vdls::bench::SceneByName(w, extra))
    {
      Log("vdls-bench-gpu: no scene %s (--list names them; ctN and ctNxM are CT phantoms)",
        w.c_str());
      return false;
    }
    out.push_back(extra);
  }
  return true;
}

// One mapper in its own offscreen window, as vdls.scenes.make_scene sets it up.
struct View
{
  std::string Label;
  vtkSmartPointer<vtkGPUVolumeRayCastMapper> Mapper;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window;
  std::vector<double> Times;
  double First = 0.0;
  std::vector<unsigned char> Pixels;

  View(const std::string& label, vtkGPUVolumeRayCastMapper* mapper, vtkImageData* image,
    const Scene& scene, const Options& o, double sampleDistance)
    : Label(label)
    , Mapper(mapper)
  {
    mapper->SetAutoAdjustSampleDistances(0);
    mapper->SetSampleDistance(sampleDistance);
    mapper->SetInputData(image);
    vdls::bench::SetBlendMode(mapper, scene.Blend);
    if (scene.Cut)
    {
      scene.Cut(mapper, image);
    }
    double range[2];
    image->GetPointData()->GetScalars()->GetRange(range);
    this->Volume->SetMapper(mapper);
    this->Volume->SetProperty(scene.Property(range[0], range[1]));
    this->Renderer->AddVolume(this->Volume);
    this->Renderer->SetBackground(Background[0], Background[1], Background[2]);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetSize(o.Width, o.Height);
    this->Window->SetMultiSamples(0);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->ResetCamera();
    vtkCamera* camera = this->Renderer->GetActiveCamera();
    camera->Azimuth(35);
    camera->Elevation(25);
    this->Renderer->ResetCameraClippingRange();
  }

  // Seconds of one frame at `camera`, to completion (glFinish).
  double Render(vtkCamera* camera)
  {
    this->Renderer->GetActiveCamera()->DeepCopy(camera);
    this->Renderer->ResetCameraClippingRange();
    const double t0 = Now();
    this->Window->Render();
    this->Window->WaitForCompletion();
    return Now() - t0;
  }

  // The colour buffer of the last frame (RGB, bottom row first), without rendering again.
  void Grab()
  {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(this->Window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();
    grab->Update();
    vtkDataArray* scalars = grab->GetOutput()->GetPointData()->GetScalars();
    auto* bytes = vtkUnsignedCharArray::SafeDownCast(scalars);
    this->Pixels.clear();
    if (bytes && bytes->GetNumberOfValues() > 0)
    {
      this->Pixels.assign(bytes->GetPointer(0), bytes->GetPointer(0) + bytes->GetNumberOfValues());
    }
  }

  // Fraction of the pixels that differ from the background by more than 8 levels.
  double Coverage() const
  {
    const std::size_t n = this->Pixels.size() / 3;
    std::size_t covered = 0;
    for (std::size_t p = 0; p < n; ++p)
    {
      int d = 0;
      for (int c = 0; c < 3; ++c)
      {
        d = std::max(d, std::abs(int(this->Pixels[3 * p + c]) - int(255.0 * Background[c])));
      }
      covered += d > 8 ? 1 : 0;
    }
    return n ? double(covered) / double(n) : 0.0;
  }

  void Close()
  {
    this->Window->MakeCurrent(); // release this window's GL objects in its own context
    this->Window->Finalize();
  }
};

double MeanSquaredError(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
  if (a.size() != b.size() || a.empty())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double d = double(a[i]) - double(b[i]);
    sum += d * d;
  }
  return sum / double(a.size());
}

double PSNROfMSE(double mse)
{
  return mse == 0.0 ? std::numeric_limits<double>::infinity()
                    : 10.0 * std::log10(255.0 * 255.0 / mse);
}

struct Result
{
  std::string Name, Title, Volume, Blend, EmptyBecause;
  double FirstVDLS = 0, FirstVTK = 0;
  std::vector<double> MsVDLS, MsVTK;
  double FpsVDLS = 0, FpsVTK = 0, PSNR = 0;
  double CoverageVDLS = 0, CoverageVTK = 0;
  double SamplesPerFrame = 0;
  double SettleSeconds = 0;
  bool Settled = true;
  int Boxes = 0;
};

std::string VolumeText(vtkImageData* image)
{
  int dims[3];
  image->GetDimensions(dims);
  std::ostringstream os;
  os << dims[0] << "x" << dims[1] << "x" << dims[2] << " "
     << image->GetPointData()->GetScalars()->GetDataTypeAsString();
  return os.str();
}

// The camera of frame `frame` of `frames` (0: the warm-up): BenchMappers.frame_camera.
void FrameCamera(vtkCamera* base, int frame, int frames, vtkCamera* out)
{
  out->DeepCopy(base);
  out->Azimuth(360.0 * frame / (frames + 1));
  out->OrthogonalizeViewUp();
}

Result RunScene(int step, int steps, const Scene& scene, const Options& o)
{
  Result r;
  r.Name = scene.Name;
  r.Title = scene.Title;
  r.Blend = scene.Blend;
  r.EmptyBecause = scene.EmptyBecause;
  const double t0 = Now();
  vtkSmartPointer<vtkImageData> image = scene.Make();
  r.Volume = VolumeText(image);
  Log("[%d/%d] %s: %s generated in %.2f s", step, steps, scene.Name.c_str(), r.Volume.c_str(),
    Now() - t0);
  double spacing[3];
  image->GetSpacing(spacing);
  const double d = o.SampleDistance *
    std::min({ std::abs(spacing[0]), std::abs(spacing[1]), std::abs(spacing[2]) });

  vtkNew<vtkVDLSVolumeMapper> vdlsMapper;
  vtkNew<vtkOpenGLGPUVolumeRayCastMapper> vtkMapper;
  vtkMapper->LockSampleDistanceToInputSpacingOff();
  vtkMapper->UseJitteringOff();
  vtkMapper->SetImageSampleDistance(1.0);
  View vdls("VDLS", vdlsMapper, image, scene, o, d);
  View vtk("VTK", vtkMapper, image, scene, o, d);
  View* views[2] = { &vdls, &vtk };

  // BenchMappers.base_camera: make_scene's camera zoomed 1.2x.
  vtkNew<vtkCamera> base;
  base->DeepCopy(vdls.Renderer->GetActiveCamera());
  base->Zoom(1.2);
  vtkNew<vtkCamera> camera;

  FrameCamera(base, 0, o.Frames, camera);
  for (View* v : views)
  {
    v->First = v->Render(camera);
  }
  r.FirstVDLS = vdls.First;
  r.FirstVTK = vtk.First;
  Log("[%d/%d] %s: first frame VDLS %.3f s, VTK %.3f s", step, steps, scene.Name.c_str(),
    vdls.First, vtk.First);

  // VDLS's homo-region hull (composite with space leaping; the bricks' hull stands in until
  // the regions are ready): drawn untimed until it is in use.
  if (scene.Blend == "composite" && vdlsMapper->GetSpaceLeaping() && o.SettleSeconds > 0)
  {
    const double s0 = Now();
    r.Settled = vdlsMapper->GetHullLastRender() == vtkVDLSVolumeMapper::HULL_REGIONS;
    while (!r.Settled && Now() - s0 < o.SettleSeconds)
    {
      vdls.Render(camera);
      r.Settled = vdlsMapper->GetHullLastRender() == vtkVDLSVolumeMapper::HULL_REGIONS;
    }
    r.SettleSeconds = Now() - s0;
    if (r.SettleSeconds > 0.05 || !r.Settled)
    {
      Log("[%d/%d] %s: VDLS's space-leaping hull %s after %.2f s", step, steps, scene.Name.c_str(),
        r.Settled ? "in use" : "still not in use", r.SettleSeconds);
    }
  }

  std::vector<double> mses;
  double samples = 0.0;
  for (int f = 1; f <= o.Frames; ++f)
  {
    FrameCamera(base, f, o.Frames, camera);
    View* order[2] = { views[f % 2], views[(f + 1) % 2] };
    for (View* v : order)
    {
      v->Times.push_back(v->Render(camera));
      v->Grab();
    }
    samples += vdlsMapper->GetNumberOfSamplesLastRender();
    r.Boxes = vdlsMapper->GetNumberOfProxyBoxesLastRender();
    mses.push_back(MeanSquaredError(vdls.Pixels, vtk.Pixels));
    Log("[%d/%d] %s: frame %d/%d: VDLS %.2f ms, VTK %.2f ms, PSNR %.2f dB", step, steps,
      scene.Name.c_str(), f, o.Frames, 1000.0 * vdls.Times.back(), 1000.0 * vtk.Times.back(),
      PSNROfMSE(mses.back()));
  }
  double sumVDLS = 0, sumVTK = 0, sumMSE = 0;
  for (int f = 0; f < o.Frames; ++f)
  {
    sumVDLS += vdls.Times[f];
    sumVTK += vtk.Times[f];
    sumMSE += mses[f];
    r.MsVDLS.push_back(1000.0 * vdls.Times[f]);
    r.MsVTK.push_back(1000.0 * vtk.Times[f]);
  }
  r.FpsVDLS = o.Frames / sumVDLS;
  r.FpsVTK = o.Frames / sumVTK;
  r.PSNR = PSNROfMSE(sumMSE / o.Frames);
  r.CoverageVDLS = vdls.Coverage();
  r.CoverageVTK = vtk.Coverage();
  r.SamplesPerFrame = samples / o.Frames;
  Log("[%d/%d] %s: VDLS %.3f fps, VTK %.3f fps, ratio %.2f, PSNR %.2f dB", step, steps,
    scene.Name.c_str(), r.FpsVDLS, r.FpsVTK, r.FpsVDLS / r.FpsVTK, r.PSNR);
  for (View* v : views)
  {
    v->Close();
  }
  return r;
}

// OpenGL vendor, renderer and version (glGetString) of a window, from ReportCapabilities().
std::vector<std::string> GLStrings(int& status)
{
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(8, 8);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  window->Render();
  std::vector<std::string> out{ "?", "?", "?", window->GetClassName() };
  const char* caps = window->ReportCapabilities();
  std::istringstream lines(caps ? caps : "");
  std::string line;
  const char* keys[3] = {
    "OpenGL vendor string:", "OpenGL renderer string:", "OpenGL version string:"
  };
  while (std::getline(lines, line))
  {
    for (int i = 0; i < 3; ++i)
    {
      if (line.rfind(keys[i], 0) == 0)
      {
        std::string v = line.substr(std::strlen(keys[i]));
        v.erase(0, v.find_first_not_of(" \t"));
        out[i] = v;
      }
    }
  }
  status = out[1] == "?" ? 1 : 0;
  window->Finalize();
  return out;
}

std::string Fixed(double v, int digits)
{
  if (std::isinf(v))
  {
    return "inf";
  }
  if (std::isnan(v))
  {
    return "nan";
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// Mean milliseconds per frame, with the fastest frame in brackets.
std::string Milliseconds(const std::vector<double>& ms)
{
  double sum = 0;
  for (double m : ms)
  {
    sum += m;
  }
  const double fastest = *std::min_element(ms.begin(), ms.end());
  const int digits = sum / ms.size() < 10 ? 2 : 1;
  return Fixed(sum / ms.size(), digits) + " (" + Fixed(fastest, digits) + ")";
}

double GeometricMean(const std::vector<double>& v)
{
  double s = 0;
  for (double x : v)
  {
    s += std::log(x);
  }
  return v.empty() ? 0.0 : std::exp(s / v.size());
}

void PrintReport(const std::vector<Result>& results, const std::vector<std::string>& gl,
  const Options& o, double wall)
{
  std::printf("# vdls-bench-gpu: vtkVDLSVolumeMapper and vtkOpenGLGPUVolumeRayCastMapper\n\n");
  std::printf("- OpenGL renderer: **%s** (vendor %s; version %s)\n", gl[1].c_str(), gl[0].c_str(),
    gl[2].c_str());
  const char* glxVendor = std::getenv("__GLX_VENDOR_LIBRARY_NAME");
  const char* display = std::getenv("DISPLAY");
  std::printf("- window: %dx%d offscreen %s on DISPLAY %s; __GLX_VENDOR_LIBRARY_NAME %s\n", o.Width,
    o.Height, gl[3].c_str(), display ? display : "(none)", glxVendor ? glxVendor : "(unset)");
  std::printf("- VTK %s; %d timed frame(s) per scene after a warm-up (the first frame), the camera "
              "turning 360/%d degrees a frame, the two mappers in turn; each frame Render() + "
              "glFinish; sample distance %g voxel for both (AutoAdjustSampleDistances off; VDLS "
              "defaults, VTK's mapper unjittered)\n",
    vtkVersion::GetVTKVersion(), o.Frames, o.Frames + 1, o.SampleDistance);
  std::printf("- ms/frame: the mean, the fastest frame in brackets; PSNR: VDLS's picture against "
              "VTK's (8-bit RGB, whole window, mean squared error over the timed frames)\n\n");
  std::printf("| scene | volume | first frame s VDLS / VTK | VDLS ms/frame | VTK ms/frame | "
              "VDLS fps | VTK fps | VDLS / VTK | PSNR dB |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<double> sceneRatios, blendRatios;
  for (const Result& r : results)
  {
    const double ratio = r.FpsVDLS / r.FpsVTK;
    (r.Name.rfind("blend-", 0) == 0 ? blendRatios : sceneRatios).push_back(ratio);
    std::printf("| %s | %s | %s / %s | %s | %s | %s | %s | **%sx** | %s |\n", r.Name.c_str(),
      r.Volume.c_str(), Fixed(r.FirstVDLS, 3).c_str(), Fixed(r.FirstVTK, 3).c_str(),
      Milliseconds(r.MsVDLS).c_str(), Milliseconds(r.MsVTK).c_str(),
      Fixed(r.FpsVDLS, r.FpsVDLS < 100 ? 3 : 1).c_str(),
      Fixed(r.FpsVTK, r.FpsVTK < 100 ? 3 : 1).c_str(), Fixed(ratio, 2).c_str(),
      Fixed(r.PSNR, 2).c_str());
  }
  std::printf("\n");
  if (!sceneRatios.empty())
  {
    std::printf("Geometric mean VDLS / VTK fps over %zu scene(s): **%.2fx**.\n", sceneRatios.size(),
      GeometricMean(sceneRatios));
  }
  if (!blendRatios.empty())
  {
    std::printf("Geometric mean VDLS / VTK fps over %zu blend mode(s): **%.2fx**.\n",
      blendRatios.size(), GeometricMean(blendRatios));
  }
  for (const Result& r : results)
  {
    if (!r.EmptyBecause.empty())
    {
      std::printf("Note: %s: both pictures are empty by design, as in BenchMappers.py (%s): "
                  "VDLS covers %.1f%% of the window, VTK %.1f%%.\n",
        r.Name.c_str(), r.EmptyBecause.c_str(), 100.0 * r.CoverageVDLS, 100.0 * r.CoverageVTK);
    }
    if (!r.Settled)
    {
      std::printf("Note: %s: VDLS's space-leaping hull was not in use after %.1f s; its timed "
                  "frames went without it.\n",
        r.Name.c_str(), r.SettleSeconds);
    }
  }
  std::printf("VTK errors: %d, warnings: %d; %.1f s in all.\n", Errors, Warnings, wall);
}

int DumpVolumes(const std::vector<Scene>& scenes, const std::string& dir)
{
  std::vector<std::string> done;
  for (const Scene& s : scenes)
  {
    if (s.Name.rfind("blend-", 0) == 0)
    {
      continue; // the CT phantom of the sweep is the ctN scene's volume
    }
    vtkSmartPointer<vtkImageData> image = s.Make();
    vtkDataArray* scalars = image->GetPointData()->GetScalars();
    int dims[3];
    image->GetDimensions(dims);
    const std::string path = dir + "/" + s.Name + ".raw";
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(scalars->GetVoidPointer(0)),
      static_cast<std::streamsize>(scalars->GetNumberOfValues() * scalars->GetDataTypeSize()));
    if (!out)
    {
      Log("vdls-bench-gpu: cannot write %s", path.c_str());
      return 1;
    }
    std::printf("%s\t%d\t%d\t%d\t%s\t%s\n", s.Name.c_str(), dims[0], dims[1], dims[2],
      scalars->GetDataTypeAsString(), path.c_str());
  }
  return 0;
}
}

int main(int argc, char* argv[])
{
  Options o;
  if (!ParseOptions(argc, argv, o))
  {
    return 1;
  }
  std::vector<Scene> scenes;
  if (!SelectScenes(o, scenes))
  {
    return 1;
  }
  if (o.List)
  {
    for (const Scene& s : scenes)
    {
      std::printf("%s\t%s\n", s.Name.c_str(), s.Title.c_str());
    }
    return 0;
  }
  if (!o.DumpDir.empty())
  {
    return DumpVolumes(scenes, o.DumpDir);
  }
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    Log("vdls-bench-gpu: DISPLAY is not set: run it under an X server (Xvfb; the packed run.sh "
        "starts one)");
    return 1;
  }

  vtkNew<vtkCallbackCommand> onMessage;
  onMessage->SetCallback(CountMessage);
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::ErrorEvent, onMessage);
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::WarningEvent, onMessage);

  const double start = Now();
  int status = 0;
  const std::vector<std::string> gl = GLStrings(status);
  Log("vdls-bench-gpu: OpenGL renderer %s (vendor %s, version %s), %s", gl[1].c_str(),
    gl[0].c_str(), gl[2].c_str(), gl[3].c_str());
  if (status != 0)
  {
    Log("vdls-bench-gpu: no OpenGL context");
    return 1;
  }
  // glvnd falls back to the X server's vendor (Xvfb: Mesa) when the one asked for cannot be
  // loaded: a GPU run must not pass for llvmpipe.
  const char* vendor = std::getenv("__GLX_VENDOR_LIBRARY_NAME");
  if (vendor && *vendor && std::string(vendor) != "mesa" &&
    (gl[0].find("Mesa") != std::string::npos || gl[1].find("llvmpipe") != std::string::npos))
  {
    Log("vdls-bench-gpu: __GLX_VENDOR_LIBRARY_NAME=%s, but the renderer is %s (%s): glvnd did "
        "not load libGLX_%s.so.0 (is it on LD_LIBRARY_PATH or in the linker's cache?)",
      vendor, gl[1].c_str(), gl[0].c_str(), vendor);
    return 4;
  }

  std::vector<Result> results;
  int step = 0;
  for (const Scene& s : scenes)
  {
    ++step;
    Log("[%d/%zu] %s: %s", step, scenes.size(), s.Name.c_str(), s.Title.c_str());
    results.push_back(RunScene(step, static_cast<int>(scenes.size()), s, o));
  }
  PrintReport(results, gl, o, Now() - start);

  int exitCode = Errors > 0 ? 1 : 0;
  for (const Result& r : results)
  {
    if (r.EmptyBecause.empty() && (r.CoverageVDLS < 0.01 || r.CoverageVTK < 0.01))
    {
      Log("vdls-bench-gpu: %s: blank picture (VDLS covers %.1f%% of the window, VTK %.1f%%)",
        r.Name.c_str(), 100.0 * r.CoverageVDLS, 100.0 * r.CoverageVTK);
      exitCode = 1;
    }
    else if (o.MinPSNR >= 0 && !(r.PSNR >= o.MinPSNR))
    {
      Log("vdls-bench-gpu: %s: PSNR %.2f dB is below --min-psnr %.2f", r.Name.c_str(), r.PSNR,
        o.MinPSNR);
      exitCode = exitCode ? exitCode : 3;
    }
  }
  if (Errors > 0)
  {
    Log("vdls-bench-gpu: %d VTK error(s)", Errors);
  }
  return exitCode;
}
