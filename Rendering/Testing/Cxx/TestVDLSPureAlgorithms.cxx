// The GL-free algorithms of the mapper: the screen quadtree and the ray frame geometry.
#include "vdlsRayFrame.h"
#include "vdlsScreenQuadtree.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <iostream>
#include <random>

namespace
{
int Fail(const char* what)
{
  std::cerr << "FAILED: " << what << "\n";
  return 1;
}

// Every pixel with samples lies in exactly one node whose LMSP is at least its count.
bool Covers(
  const std::vector<vdls::QuadtreeNode>& nodes, const std::vector<float>& counts, int w, int h)
{
  std::vector<int> hits(counts.size(), 0);
  for (const auto& n : nodes)
  {
    for (int y = n.Rect[1]; y < n.Rect[3]; ++y)
    {
      for (int x = n.Rect[0]; x < n.Rect[2]; ++x)
      {
        if (x < 0 || y < 0 || x >= w || y >= h)
        {
          return false;
        }
        ++hits[y * w + x];
        if (counts[y * w + x] > n.LMSP)
        {
          return false;
        }
      }
    }
  }
  for (size_t i = 0; i < counts.size(); ++i)
  {
    if (hits[i] > 1 || (counts[i] > 0 && hits[i] != 1))
    {
      return false;
    }
  }
  return true;
}
}

int TestVDLSPureAlgorithms(int, char*[])
{
  // Quadtree: a uniform 64x64 screen with leaves of 8 merges into one root.
  std::vector<float> flat(64 * 64, 10.0f);
  auto nodes = vdls::BuildScreenQuadtree(flat, 64, 64, { { 0, 0 } }, 8, 4);
  if (nodes.size() != 1 || nodes[0].LMSP != 10 || nodes[0].Rect[2] != 64)
  {
    return Fail("uniform screen did not merge into one node");
  }
  // Threshold 0 never merges: 64 leaves.
  nodes = vdls::BuildScreenQuadtree(flat, 64, 64, { { 0, 0 } }, 8, 0);
  if (nodes.size() != 64)
  {
    return Fail("threshold 0 merged");
  }
  // Random counts, odd sizes, an origin: exact cover, LMSP bounds, fewer fragment-layers than
  // drawing the whole screen for the global maximum.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial)
  {
    const int w = 1 + rng() % 150, h = 1 + rng() % 90;
    std::vector<float> counts(w * h);
    float maxCount = 0;
    for (int y = 0; y < h; ++y)
    {
      for (int x = 0; x < w; ++x)
      {
        const double r = std::hypot(x - w / 2.0, y - h / 2.0);
        counts[y * w + x] = r < w / 3.0 ? std::floor(100 - r + rng() % 3) : 0.0f;
        maxCount = std::max(maxCount, counts[y * w + x]);
      }
    }
    for (int leaf : { 1, 4, 16, 32 })
    {
      for (int threshold : { 0, 5, 1000 })
      {
        nodes = vdls::BuildScreenQuadtree(counts, w, h, { { 0, 0 } }, leaf, threshold);
        if (!Covers(nodes, counts, w, h))
        {
          return Fail("quadtree does not cover the rays exactly");
        }
        if (vdls::QuadtreeFragmentLayers(nodes) > double(w) * h * maxCount + 1e-9)
        {
          return Fail("quadtree costs more than the bounding screen");
        }
      }
    }
    // Active rectangles shrink with the layer.
    nodes = vdls::BuildScreenQuadtree(counts, w, h, { { 0, 0 } }, 8, 5);
    if (vdls::ActiveRects(nodes, 0).size() < vdls::ActiveRects(nodes, 90).size() ||
      !vdls::ActiveRects(nodes, static_cast<int>(maxCount)).empty())
    {
      return Fail("active rectangles");
    }
  }
  // An origin shifts the rectangles.
  nodes = vdls::BuildScreenQuadtree(flat, 64, 64, { { 10, 20 } }, 8, 4);
  if (nodes[0].Rect[0] != 10 || nodes[0].Rect[1] != 20 || nodes[0].Rect[3] != 84)
  {
    return Fail("origin");
  }

  // Ray frame: a 10x20x30 box, spacing (1, 2, 0.5), seen from +z.
  const int extent[6] = { 0, 9, 0, 19, 0, 29 };
  vdls::Box box = vdls::PaddedIndexBox(extent);
  const int slab[6] = { 0, 9, 0, 0, 0, 29 };
  vdls::Box padded = vdls::PaddedIndexBox(slab);
  if (padded[2] != -0.5 || padded[3] != 0.5 || box[1] != 9.0)
  {
    return Fail("padded box");
  }
  const glm::dmat4 indexToWorld = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 2.0, 0.5));
  const glm::dmat4 view =
    glm::lookAt(glm::dvec3(4.5, 19, 60), glm::dvec3(4.5, 19, 7.25), glm::dvec3(0, 1, 0));
  const glm::dmat4 proj = glm::perspective(glm::radians(30.0), 1.0, 1.0, 200.0);
  vdls::RayFrame frame;
  if (!frame.Set(indexToWorld, view, proj, box))
  {
    return Fail("frame");
  }
  const double diag = std::sqrt(9.0 * 9 + 38.0 * 38 + 14.5 * 14.5);
  if (std::abs(frame.WorldDiagonal(box) - diag) > 1e-9)
  {
    return Fail("world diagonal");
  }
  if (frame.MaximumSamples(box, 0.5, 1 << 20) != static_cast<int>(std::floor(diag / 0.5)) + 1)
  {
    return Fail("maximum samples");
  }
  auto rect = frame.ProjectBox(box, 200, 200);
  if (!(rect[0] > 0 && rect[2] < 200 && rect[0] < 100 && rect[2] > 100))
  {
    return Fail("projected box");
  }
  // Far origin: the same frame translated by 1e7 projects identically.
  const glm::dvec3 far(1e7, -3e6, 5e6);
  vdls::RayFrame farFrame;
  farFrame.Set(glm::translate(glm::dmat4(1.0), far) * indexToWorld,
    view * glm::translate(glm::dmat4(1.0), -far), proj, box);
  if (farFrame.ProjectBox(box, 200, 200) != rect)
  {
    return Fail("far origin changes the projection");
  }
  const glm::dmat4 d = farFrame.IndexToClip - frame.IndexToClip;
  for (int c = 0; c < 4; ++c)
  {
    for (int r = 0; r < 4; ++r)
    {
      if (std::abs(d[c][r]) > 1e-6)
      {
        return Fail("far origin: composed matrix differs");
      }
    }
  }
  // Eye inside: the whole viewport.
  vdls::RayFrame inside;
  inside.Set(indexToWorld,
    glm::lookAt(glm::dvec3(4.5, 19, 7), glm::dvec3(4.5, 19, 0), glm::dvec3(0, 1, 0)), proj, box);
  if (inside.ProjectBox(box, 50, 40) != std::array<int, 4>{ { 0, 0, 50, 40 } })
  {
    return Fail("eye inside the box");
  }
  // Samples on a segment and incremental drift (the reason positions are direct).
  if (vdls::SamplesOnSegment(0, 10, 1) != 11 || vdls::SamplesOnSegment(5, 4, 1) != 0)
  {
    return Fail("samples on segment");
  }
  const double drift = vdls::IncrementalDrift(
    glm::dvec3(100.3, 200.7, 50.1), glm::dvec3(0.0013, 0.0021, 0.0007), 5000);
  std::cout << "incremental drift after 5000 float steps: " << drift << " voxels\n";
  if (!(drift > 1e-4) || vdls::IncrementalDrift(glm::dvec3(1), glm::dvec3(0.5), 4) != 0.0)
  {
    return Fail("incremental drift");
  }
  std::cout << "TestVDLSPureAlgorithms passed\n";
  return 0;
}
