/**
 * @class   vtkHybridTileCover
 * @brief   The rectangles of a tile whose packets have rays: what the slab pass rasterizes.
 *
 * A tile's packets that meet no non-empty space have no ray (no span). Drawn as one quad over
 * the tile, their pixels still run the slab shader, which finds no span and stops. On a GPU
 * that costs little, but a software rasterizer runs a shader in lanes of several pixels under
 * a mask and executes every branch and the first pass of every loop whatever the mask holds
 * (Mesa's llvmpipe: a pixel that only finds it has no ray costs about 17 ns, against 3.6 ms for
 * a whole 512 x 512 frame of a trivial shader); MNI152 at 512 x 512 has 40 % of its pixels
 * without a ray. The cover lists those pixels out: per row of packets, the runs of packets
 * with spans, and a run that repeats the one below it (the same columns) extends that
 * rectangle upwards instead of starting one, so that a filled tile is one rectangle and the
 * rectangles stay few (each is two triangles).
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

  /// The cover of `tile` (its Index, packet counts, origin and size).
  void Build(const vtkHybridRayTile& tile);

  const std::vector<Rect>& GetRects() const { return this->Rects; }
  /// Whether the one rectangle is the whole tile (every packet has a ray).
  bool IsWholeTile() const { return this->WholeTile; }
  /// Pixels covered.
  long long GetPixels() const;

  /**
   * Two triangles a rectangle, 4 floats a vertex (x, y in normalized device coordinates of a
   * `width` x `height` viewport over the ray grid, then the same point in [0, 1] texture
   * coordinates), into `vertices`; returns the number of vertices.
   */
  int Triangles(int width, int height, std::vector<float>& vertices) const;

private:
  std::vector<Rect> Rects;
  bool WholeTile = false;
};

#endif
