#include "vtkHybridTileCover.h"

#include <algorithm> // for std::min

//------------------------------------------------------------------------------
void vtkHybridTileCover::Build(const vtkHybridRayTile& tile)
{
  this->Rects.clear();
  this->WholeTile = false;
  const int p = tile.PacketSize;
  const int nx = tile.PacketsX, ny = tile.PacketsY;
  if (p <= 0 || nx <= 0 || ny <= 0 ||
    tile.Index.size() < static_cast<size_t>(nx) * ny * vtkHybridRayTile::IndexComponents)
  {
    return;
  }
  auto live = [&](int i, int j) {
    return tile.Index[(static_cast<size_t>(j) * nx + i) * vtkHybridRayTile::IndexComponents + 1] > 0;
  };
  const int xEnd = tile.X0 + tile.Width, yEnd = tile.Y0 + tile.Height;
  // The rectangles that end at the top of the previous row (indices into Rects), by column.
  std::vector<size_t> open, next;
  for (int j = 0; j < ny; ++j)
  {
    const int y0 = tile.Y0 + j * p, y1 = std::min(y0 + p, yEnd);
    next.clear();
    size_t k = 0; // the next candidate of `open` (runs are found left to right)
    for (int i = 0; i < nx;)
    {
      if (!live(i, j))
      {
        ++i;
        continue;
      }
      int e = i + 1;
      while (e < nx && live(e, j))
      {
        ++e;
      }
      const int x0 = tile.X0 + i * p, x1 = std::min(tile.X0 + e * p, xEnd);
      while (k < open.size() && this->Rects[open[k]].X0 < x0)
      {
        ++k;
      }
      if (k < open.size() && this->Rects[open[k]].X0 == x0 && this->Rects[open[k]].X1 == x1)
      {
        this->Rects[open[k]].Y1 = y1; // the same columns as below: grow that rectangle
        next.push_back(open[k]);
        ++k;
      }
      else
      {
        this->Rects.push_back({ x0, y0, x1, y1 });
        next.push_back(this->Rects.size() - 1);
      }
      i = e;
    }
    open.swap(next);
  }
  this->WholeTile = this->Rects.size() == 1 && this->Rects[0].X0 == tile.X0 &&
    this->Rects[0].Y0 == tile.Y0 && this->Rects[0].X1 == xEnd && this->Rects[0].Y1 == yEnd;
}

//------------------------------------------------------------------------------
long long vtkHybridTileCover::GetPixels() const
{
  long long n = 0;
  for (const Rect& r : this->Rects)
  {
    n += static_cast<long long>(r.X1 - r.X0) * (r.Y1 - r.Y0);
  }
  return n;
}

//------------------------------------------------------------------------------
int vtkHybridTileCover::Triangles(int width, int height, std::vector<float>& vertices) const
{
  vertices.clear();
  if (width <= 0 || height <= 0)
  {
    return 0;
  }
  vertices.reserve(this->Rects.size() * 24);
  const float sx = 1.0f / width, sy = 1.0f / height;
  auto vertex = [&](int x, int y) {
    const float u = x * sx, v = y * sy;
    vertices.insert(vertices.end(), { 2.0f * u - 1.0f, 2.0f * v - 1.0f, u, v });
  };
  for (const Rect& r : this->Rects)
  {
    vertex(r.X0, r.Y0);
    vertex(r.X1, r.Y0);
    vertex(r.X1, r.Y1);
    vertex(r.X0, r.Y0);
    vertex(r.X1, r.Y1);
    vertex(r.X0, r.Y1);
  }
  return static_cast<int>(vertices.size() / 4);
}
