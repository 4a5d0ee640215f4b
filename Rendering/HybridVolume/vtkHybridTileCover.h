/**
 * @class   vtkHybridTileCover
 * @brief   The rectangles of a tile that the slab pass rasterizes: around its packets with rays.
 *
 * A tile's packets that meet no non-empty space have no ray (no span). Drawn as one quad over
 * the tile, their pixels still run the slab shader, which finds no span and stops. On a GPU
 * that costs little, but a software rasterizer runs a shader in lanes of several pixels under
 * a mask and executes every branch and the first pass of every loop whatever the mask holds
 * (Mesa's llvmpipe, 512 x 512: a frame of the slab shader with every lane dead cost 8.0 ms, of
 * a trivial shader 3.6 ms, about 17 ns a pixel); MNI152 at 512 x 512 has 40 % of its pixels
 * without a ray. Only what a pixel's coverage leaves out is skipped there, in groups of pixels.
 *
 * Rectangles are not free either: each is two triangles, and the 4 x 4 blocks their common
 * diagonal crosses are shaded twice, once for each triangle (a rectangle one block high is
 * shaded twice all along). The cover therefore groups consecutive rows of packets with rays
 * into bands, each drawn as its bounding rectangle, and chooses the partition of least cost
 * by dynamic programming over the rows: a rectangle costs its dead blocks, DiagonalWeight for
 * each block its diagonal crosses and RectangleWeight for its set-up (RectangleCost); when the
 * whole tile as one quad costs no more, the cover is the whole tile. Measured on llvmpipe
 * with one rectangle per run of packets a row (no bands): MNI152 512 x 512, 24 rectangles, at
 * 4 voxels 18.2 -> 16.2 ms; the frog's labels 256 x 256, 70 thin rectangles whose diagonals
 * crossed 2157 blocks against 1625 dead ones avoided, at 4 / 1 voxels 10.7 -> 12.2 / 20.9 ->
 * 24.3 ms: hence the bands and the cost.
 *
 * Pure CPU logic, no OpenGL: tested on synthetic tiles (TestHybridTileCover).
 */
#ifndef vtkHybridTileCover_h
#define vtkHybridTileCover_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkHybridRayTile.h"                     // for vtkHybridRayTile

#include <vector> // for std::vector

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridTileCover
{
public:
  /// A rectangle of pixels [X0, X1) x [Y0, Y1) in the ray grid (not the tile).
  struct Rect
  {
    int X0, Y0, X1, Y1;
  };

  /// Cost of a block the diagonal of a rectangle crosses, in dead blocks.
  static constexpr double DiagonalWeight = 1.5;
  /// Cost of a rectangle's set-up, in dead blocks.
  static constexpr double RectangleWeight = 4.0;

  /// The cost (in dead 4 x 4 blocks) of a width x height rectangle holding `live` pixels of rays.
  static double RectangleCost(int width, int height, long long live);

  /// The cover of `tile` (its Index, packet counts, origin and size).
  void Build(const vtkHybridRayTile& tile);

  /// Disjoint rectangles inside the tile that hold every pixel of its packets with rays.
  const std::vector<Rect>& GetRects() const { return this->Rects; }
  /// Whether the cover is the whole tile (one rectangle: the quad over the tile).
  bool IsWholeTile() const { return this->WholeTile; }
  /// Pixels covered.
  long long GetPixels() const;
  ///@{
  /// The cost of the chosen cover and of the whole tile as one rectangle (RectangleCost).
  double GetCost() const { return this->Cost; }
  double GetWholeTileCost() const { return this->WholeTileCost; }
  ///@}

  /**
   * Two triangles a rectangle, 4 floats a vertex (x, y in normalized device coordinates of a
   * `width` x `height` viewport over the ray grid, then the same point in [0, 1] texture
   * coordinates), into `vertices`; returns the number of vertices.
   */
  int Triangles(int width, int height, std::vector<float>& vertices) const;

private:
  std::vector<Rect> Rects;
  bool WholeTile = false;
  double Cost = 0.0;
  double WholeTileCost = 0.0;
};

#endif
