// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsScreenQuadtree.h
 * @brief  The paper's dynamic screen quadtree (§4.2), on the CPU, without GL.
 *
 * The screen (the ray set-up target) is divided into square leaf tiles; each keeps LMSP,
 * the largest sample count of its rays. Sibling tiles are merged, bottom up, when all four
 * exist and their LMSPs differ by less than a threshold; the parent's LMSP is their
 * maximum. Each resulting node is then drawn only for its own number of layers, so rays in
 * short tiles stop costing fragments after their last layer. With one-pixel leaves the
 * quadtree is plain per-ray ray casting.
 *
 * Tiles whose rays have no sample (LMSP 0) are not nodes at all.
 */
#ifndef vdlsScreenQuadtree_h
#define vdlsScreenQuadtree_h

#include <array>  // For rectangles
#include <vector> // For nodes

namespace vdls
{

struct QuadtreeNode
{
  std::array<int, 4> Rect; ///< pixels {x0, y0, x1, y1}, x1 and y1 exclusive
  int LMSP;                ///< largest sample count of the node's rays
};

/**
 * Builds the quadtree over a `width` x `height` grid of per-ray sample counts (`counts`,
 * row by row, bottom row first; the grid's pixel (0, 0) sits at `origin` in the target).
 * `leafSize` >= 1 pixels; siblings merge when max - min of their LMSPs < `threshold`
 * (threshold 0: never merge). Nodes come out in no particular order, with rectangles in
 * target pixels, clipped to the grid.
 */
std::vector<QuadtreeNode> BuildScreenQuadtree(const std::vector<float>& counts, int width,
  int height, const std::array<int, 2>& origin, int leafSize, int threshold);

/** The rectangles of the nodes that still have rays with samples at layer `layer`. */
std::vector<int> ActiveRects(const std::vector<QuadtreeNode>& nodes, int layer);

/** Sum over nodes of (node area x LMSP): the fragments that drawing every node costs. */
double QuadtreeFragmentLayers(const std::vector<QuadtreeNode>& nodes);

} // namespace vdls

#endif
