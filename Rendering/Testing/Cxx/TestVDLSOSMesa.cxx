// SPDX-License-Identifier: BSD-3-Clause
// vtkVDLSVolumeMapper in an OSMesa context with no X server, held against the same scene in
// an X window. One executable, three modes:
//
//   TestVDLSOSMesa --osmesa out.png   render into an OSMesa core-profile context through a
//                                     vtkGenericOpenGLRenderWindow (needs no DISPLAY)
//   TestVDLSOSMesa --x out.png        render in a normal vtkRenderWindow (X11, e.g. Xvfb)
//   TestVDLSOSMesa --compare a.png b.png maxRMS
//                                     RMS / largest channel difference of two images
//
// Each mode exits non-zero on any failure: a VTK error or warning (OpenGL errors are reported
// as warnings), a blank image, no samples drawn.
//
// How GL gets loaded under OSMesa: Debian's VTK 9.2 is X11-only and loads OpenGL through
// GLEW's GLX build (glewInit -> glXGetProcAddressARB); it has no symbol-loader hook. The
// --osmesa mode therefore runs with LD_PRELOAD="libvdlsOSMesaShim.so:libOSMesa.so.8": the
// shim answers glXGetProcAddress(ARB) with OSMesaGetProcAddress and lets glewInit succeed
// without a GLX display (vdlsOSMesaShim.c), and libOSMesa, preloaded ahead of glvnd's
// libOpenGL/libGL, provides the OpenGL 1.1 functions VTK calls directly.
// This executable itself links no OpenGL or OSMesa library: it finds the OSMesa entry points
// at run time, so the --x mode is an ordinary X client with nothing interposed. The --osmesa
// mode checks both preloads took effect before it draws anything.
#include "vdlsTestPhantom.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkGenericOpenGLRenderWindow.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOutputWindow.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVDLSVolumeMapper.h"
#include "vtkVolume.h"
#include "vtkWindowToImageFilter.h"

// Types and constants only: nothing from libOSMesa is linked (see above).
#include <GL/osmesa.h>

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace
{
constexpr int Width = 200;
constexpr int Height = 200;

int ErrorCount = 0;

void CountError(vtkObject*, unsigned long event, void*, void* callData)
{
  ++ErrorCount;
  std::fprintf(stderr, "VTK %s: %s\n", event == vtkCommand::ErrorEvent ? "error" : "warning",
    callData ? static_cast<const char*>(callData) : "");
}

int Fail(const std::string& message)
{
  std::fprintf(stderr, "TestVDLSOSMesa: FAILED: %s\n", message.c_str());
  return EXIT_FAILURE;
}

// The scene: the 64^3 phantom, composite, shaded, linear interpolation, fixed camera.
struct Scene
{
  vtkNew<vtkVDLSVolumeMapper> Mapper;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkRenderer> Renderer;

  Scene()
  {
    this->Mapper->SetInputData(vdlsMakeTestPhantom(64));
    this->Mapper->SetBlendModeToComposite();
    this->Mapper->SetAutoAdjustSampleDistances(0);
    this->Mapper->SetSampleDistance(0.5);

    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(vdlsMakeTestPhantomProperty());
    this->Renderer->AddVolume(this->Volume);
    this->Renderer->SetBackground(0.1, 0.1, 0.15);

    // Fixed camera: the volume's centre seen from azimuth 30, elevation 20, distance 190.
    vtkCamera* camera = this->Renderer->GetActiveCamera();
    camera->SetFocalPoint(31.5, 31.5, 31.5);
    camera->SetPosition(31.5 + 89.26, 31.5 + 64.98, 31.5 + 154.61);
    camera->SetViewUp(0, 1, 0);
    camera->OrthogonalizeViewUp();
    camera->SetViewAngle(30);
    camera->SetClippingRange(100, 300);
  }
};

// The window's colour buffer, as the Python tests' capture() reads it.
vtkSmartPointer<vtkImageData> Capture(vtkRenderWindow* window)
{
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(grab->GetOutput());
  return image;
}

// Non-empty: enough pixels differ from the background corner, and not all alike.
std::string CheckNotBlank(vtkImageData* image)
{
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] != Width || dims[1] != Height || image->GetNumberOfScalarComponents() != 3)
  {
    return "unexpected image size or format";
  }
  const auto* p = static_cast<const unsigned char*>(image->GetScalarPointer());
  const int n = Width * Height;
  int covered = 0;
  for (int i = 0; i < n; ++i)
  {
    int d = 0;
    for (int c = 0; c < 3; ++c)
    {
      d = std::max(d, std::abs(int(p[3 * i + c]) - int(p[c])));
    }
    covered += d > 8 ? 1 : 0;
  }
  // The phantom covers about a fifth of the view.
  std::printf("pixels covered by the volume: %d of %d\n", covered, n);
  if (covered < n / 20)
  {
    std::ostringstream os;
    os << "blank image: only " << covered << " of " << n << " pixels differ from the background";
    return os.str();
  }
  return std::string();
}

void PrintCapabilities(vtkRenderWindow* window)
{
  std::istringstream caps(window->ReportCapabilities());
  std::string line;
  while (std::getline(caps, line))
  {
    if (line.rfind("OpenGL vendor", 0) == 0 || line.rfind("OpenGL renderer", 0) == 0 ||
      line.rfind("OpenGL version", 0) == 0)
    {
      std::printf("%s\n", line.c_str());
    }
  }
}

// Renders the scene in `window` (already set up), checks and writes the image.
int RenderAndWrite(vtkRenderWindow* window, Scene& scene, const char* path,
  vtkSmartPointer<vtkImageData>* imageOut = nullptr)
{
  window->SetMultiSamples(0);
  window->AddRenderer(scene.Renderer);
  window->Render();
  PrintCapabilities(window);
  vtkSmartPointer<vtkImageData> image = Capture(window);
  std::printf("window class: %s, samples drawn: %.0f, passes: %d\n", window->GetClassName(),
    scene.Mapper->GetNumberOfSamplesLastRender(), scene.Mapper->GetNumberOfPassesLastRender());

  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path);
  writer->SetInputData(image);
  writer->Write();

  if (ErrorCount > 0)
  {
    return Fail(std::to_string(ErrorCount) + " VTK error(s) or warning(s) while rendering");
  }
  if (scene.Mapper->GetNumberOfSamplesLastRender() <= 0)
  {
    return Fail("the mapper drew no samples");
  }
  std::string blank = CheckNotBlank(image);
  if (!blank.empty())
  {
    return Fail(blank);
  }
  if (imageOut)
  {
    *imageOut = image;
  }
  return EXIT_SUCCESS;
}

// The library a symbol found by the global lookup comes from ("" if none).
std::string LibraryOf(const char* symbol)
{
  void* address = dlsym(RTLD_DEFAULT, symbol);
  Dl_info info;
  if (!address || !dladdr(address, &info) || !info.dli_fname)
  {
    return std::string();
  }
  return info.dli_fname;
}

int RunOSMesa(const char* path)
{
  using CreateContextAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using GetCurrentContextFn = OSMesaContext (*)();
  using DestroyContextFn = void (*)(OSMesaContext);
  using GetProcAddressFn = OSMESAproc (*)(const char*);
  using GLXGetProcAddressFn = void (*(*)(const GLubyte*))();
  using FinishFn = void (*)();

  if (!dlsym(RTLD_DEFAULT, "vdlsOSMesaShimLoaded"))
  {
    return Fail("--osmesa needs LD_PRELOAD=<libvdlsOSMesaShim.so>:<libOSMesa.so>");
  }
  auto createContext =
    reinterpret_cast<CreateContextAttribsFn>(dlsym(RTLD_DEFAULT, "OSMesaCreateContextAttribs"));
  auto makeCurrent = reinterpret_cast<MakeCurrentFn>(dlsym(RTLD_DEFAULT, "OSMesaMakeCurrent"));
  auto getCurrentContext =
    reinterpret_cast<GetCurrentContextFn>(dlsym(RTLD_DEFAULT, "OSMesaGetCurrentContext"));
  auto destroyContext =
    reinterpret_cast<DestroyContextFn>(dlsym(RTLD_DEFAULT, "OSMesaDestroyContext"));
  auto getProcAddress =
    reinterpret_cast<GetProcAddressFn>(dlsym(RTLD_DEFAULT, "OSMesaGetProcAddress"));
  if (!createContext || !makeCurrent || !getCurrentContext || !destroyContext || !getProcAddress)
  {
    return Fail("libOSMesa's entry points are not in the process");
  }

  // What GLEW and VTK will bind to: GLX's loader must be the shim's, and OpenGL 1.1 entry
  // points must be libOSMesa's, not glvnd's (those would dispatch to no context).
  const std::string osmesaLibrary = LibraryOf("OSMesaCreateContextAttribs");
  const std::string shimLibrary = LibraryOf("vdlsOSMesaShimLoaded");
  std::printf("glXGetProcAddressARB from %s\nglViewport from %s\n",
    LibraryOf("glXGetProcAddressARB").c_str(), LibraryOf("glViewport").c_str());
  for (const char* shimmed : { "glXGetProcAddressARB", "glXGetProcAddress", "glewInit" })
  {
    if (LibraryOf(shimmed) != shimLibrary)
    {
      return Fail(std::string(shimmed) + " does not resolve to the shim");
    }
  }
  for (const char* gl11 : { "glViewport", "glReadPixels", "glGetString", "glEnable" })
  {
    if (LibraryOf(gl11) != osmesaLibrary)
    {
      return Fail(std::string(gl11) + " resolves to " + LibraryOf(gl11) +
        ", not libOSMesa: preload libOSMesa after the shim");
    }
  }
  auto glxGetProcAddress =
    reinterpret_cast<GLXGetProcAddressFn>(dlsym(RTLD_DEFAULT, "glXGetProcAddressARB"));
  if (reinterpret_cast<void*>(glxGetProcAddress(reinterpret_cast<const GLubyte*>(
        "glCreateShader"))) != reinterpret_cast<void*>(getProcAddress("glCreateShader")))
  {
    return Fail("glXGetProcAddressARB does not hand out OSMesa's functions");
  }

  const int attributes[] = { OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS,
    8, OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
    OSMESA_CONTEXT_MINOR_VERSION, 2, 0 };
  OSMesaContext context = createContext(attributes, nullptr);
  if (!context)
  {
    return Fail("OSMesaCreateContextAttribs failed (core profile 3.2)");
  }
  auto* buffer = static_cast<unsigned char*>(std::calloc(size_t(Width) * Height, 4));
  if (!buffer || !makeCurrent(context, buffer, GL_UNSIGNED_BYTE, Width, Height))
  {
    destroyContext(context);
    std::free(buffer);
    return Fail("OSMesaMakeCurrent failed");
  }

  struct Binding
  {
    OSMesaContext Context;
    unsigned char* Buffer;
    MakeCurrentFn MakeCurrent;
    GetCurrentContextFn GetCurrent;
  } binding{ context, buffer, makeCurrent, getCurrentContext };
  int result = EXIT_SUCCESS;
  {
    Scene scene;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkCallbackCommand> onMakeCurrent;
    onMakeCurrent->SetClientData(&binding);
    onMakeCurrent->SetCallback(
      [](vtkObject*, unsigned long, void* clientData, void*)
      {
        auto* b = static_cast<Binding*>(clientData);
        b->MakeCurrent(b->Context, b->Buffer, GL_UNSIGNED_BYTE, Width, Height);
      });
    vtkNew<vtkCallbackCommand> onIsCurrent;
    onIsCurrent->SetClientData(&binding);
    onIsCurrent->SetCallback(
      [](vtkObject*, unsigned long, void* clientData, void* callData)
      {
        auto* b = static_cast<Binding*>(clientData);
        *static_cast<bool*>(callData) = b->GetCurrent() == b->Context;
      });
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, onMakeCurrent);
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, onIsCurrent);
    window->SetSize(Width, Height);
    window->SetScreenSize(Width, Height);
    window->SetIsDirect(1);
    window->SetSupportsOpenGL(1);
    window->SetForceMaximumHardwareLineWidth(1.0f);
    window->SetMapped(1);
    window->SetIsCurrent(true);
    window->SetReadyForRendering(true);
    if (!window->InitializeFromCurrentContext())
    {
      result = Fail("vtkGenericOpenGLRenderWindow::InitializeFromCurrentContext failed");
    }
    vtkSmartPointer<vtkImageData> image;
    if (result == EXIT_SUCCESS)
    {
      result = RenderAndWrite(window, scene, path, &image);
    }
    if (result == EXIT_SUCCESS)
    {
      // The frame must also have reached the OSMesa buffer (row 0 at the bottom, as in VTK):
      // proof that the OSMesa context is the one that drew.
      reinterpret_cast<FinishFn>(getProcAddress("glFinish"))();
      const auto* rgb = static_cast<const unsigned char*>(image->GetScalarPointer());
      int mismatched = 0;
      for (int i = 0; i < Width * Height; ++i)
      {
        mismatched += std::memcmp(rgb + 3 * i, buffer + 4 * i, 3) != 0 ? 1 : 0;
      }
      std::printf("OSMesa buffer vs image read back by VTK: %d pixels differ\n", mismatched);
      if (mismatched != 0)
      {
        result = Fail("the OSMesa buffer does not hold the rendered frame");
      }
    }
    window->Finalize();
  }
  destroyContext(context);
  std::free(buffer);
  return result;
}

int RunX(const char* path)
{
  // An ordinary X client: nothing of the OSMesa run may be in the process.
  if (dlsym(RTLD_DEFAULT, "vdlsOSMesaShimLoaded") || dlsym(RTLD_DEFAULT, "OSMesaGetProcAddress"))
  {
    return Fail("--x must run without the OSMesa shim or libOSMesa loaded");
  }
  Scene scene;
  vtkNew<vtkRenderWindow> window;
  window->SetSize(Width, Height);
  return RenderAndWrite(window, scene, path);
}

vtkSmartPointer<vtkImageData> ReadPNG(const char* path)
{
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path))
  {
    return nullptr;
  }
  reader->SetFileName(path);
  reader->Update();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->DeepCopy(reader->GetOutput());
  return image;
}

// Root-mean-square difference in 8-bit units over all channels (the metric of
// vdls_testing.image_error), the largest channel difference and the differing pixels.
int RunCompare(const char* pathA, const char* pathB, double maxRMS)
{
  vtkSmartPointer<vtkImageData> a = ReadPNG(pathA);
  vtkSmartPointer<vtkImageData> b = ReadPNG(pathB);
  if (!a || !b)
  {
    return Fail(std::string("cannot read ") + (a ? pathB : pathA));
  }
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  const int comps = a->GetNumberOfScalarComponents();
  if (da[0] != db[0] || da[1] != db[1] || da[2] != db[2] ||
    comps != b->GetNumberOfScalarComponents())
  {
    return Fail("the images differ in size or format");
  }
  const auto* pa = static_cast<const unsigned char*>(a->GetScalarPointer());
  const auto* pb = static_cast<const unsigned char*>(b->GetScalarPointer());
  const long pixels = long(da[0]) * da[1] * da[2];
  double sum = 0.0;
  int worst = 0;
  long differing = 0;
  for (long i = 0; i < pixels; ++i)
  {
    bool differs = false;
    for (int c = 0; c < comps; ++c)
    {
      const int d = std::abs(int(pa[i * comps + c]) - int(pb[i * comps + c]));
      sum += double(d) * d;
      worst = std::max(worst, d);
      differs = differs || d != 0;
    }
    differing += differs ? 1 : 0;
  }
  const double rms = std::sqrt(sum / double(pixels * comps));
  std::printf("OSMesa vs X: RMS difference %.4f (threshold %.4f), max channel difference %d, "
              "%ld of %ld pixels differ\n",
    rms, maxRMS, worst, differing, pixels);
  if (rms > maxRMS)
  {
    return Fail("the images differ by more than the threshold");
  }
  return EXIT_SUCCESS;
}

int Usage()
{
  std::fprintf(stderr,
    "usage: TestVDLSOSMesa --osmesa out.png | --x out.png | --compare a.png b.png maxRMS\n");
  return EXIT_FAILURE;
}
}

int main(int argc, char* argv[])
{
  vtkNew<vtkCallbackCommand> onError;
  onError->SetCallback(CountError);
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::ErrorEvent, onError);
  vtkOutputWindow::GetInstance()->AddObserver(vtkCommand::WarningEvent, onError);

  int result;
  if (argc == 3 && std::strcmp(argv[1], "--osmesa") == 0)
  {
    result = RunOSMesa(argv[2]);
  }
  else if (argc == 3 && std::strcmp(argv[1], "--x") == 0)
  {
    result = RunX(argv[2]);
  }
  else if (argc == 5 && std::strcmp(argv[1], "--compare") == 0)
  {
    result = RunCompare(argv[2], argv[3], std::atof(argv[4]));
  }
  else
  {
    return Usage();
  }
  // Errors while tearing down count too.
  if (result == EXIT_SUCCESS && ErrorCount > 0)
  {
    result = Fail(std::to_string(ErrorCount) + " VTK error(s) or warning(s)");
  }
  return result;
}
