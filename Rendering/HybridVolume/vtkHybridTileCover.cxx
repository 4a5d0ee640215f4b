#include "vtkHybridTileCover.h"

#include <algorithm> // for std::min, std::max
#include <limits>    // for std::numeric_limits
#include <numeric>   // for std::gcd

//------------------------------------------------------------------------------
double vtkHybridTileCover::RectangleCost(int width, int height, long long live)
{
  // In 4 x 4 blocks (a software rasterizer's unit): the dead ones shaded, the ones the
  // diagonal between the two triangles crosses (shaded once for each), and a set-up.
  const long long bw = (width + 3) / 4, bh = (height + 3) / 4;
  const double dead = (static_cast<double>(width) * height - static_cast<double>(live)) / 16.0;
  const double diagonal = static_cast<double>(bw + bh - std::gcd(bw, bh));
  return dead + DiagonalWeight * diagonal + RectangleWeight;
}

//------------------------------------------------------------------------------
void vtkHybridTileCover::Build(const vtkHybridRayTile& tile)
{
  this->Rects.clear();
  this->WholeTile = false;
  this->Cost = this->WholeTileCost = 0.0;
  const int p = tile.PacketSize;
  const int nx = tile.PacketsX, ny = tile.PacketsY;
  if (p <= 0 || nx <= 0 || ny <= 0 || tile.Width <= 0 || tile.Height <= 0 ||
    tile.Index.size() < static_cast<size_t>(nx) * ny * vtkHybridRayTile::IndexComponents)
  {
    return;
  }
  const int xEnd = tile.X0 + tile.Width, yEnd = tile.Y0 + tile.Height;
  // Per row of packets: the first and one past the last packet with rays, and the pixels of
  // its packets with rays.
  std::vector<int> first(ny, nx), last(ny, 0);
  std::vector<long long> live(ny, 0);
  long long allLive = 0;
  for (int j = 0; j < ny; ++j)
  {
    const int rowHeight = std::min(p, yEnd - (tile.Y0 + j * p));
    for (int i = 0; i < nx; ++i)
    {
      if (tile.Index[(static_cast<size_t>(j) * nx + i) * vtkHybridRayTile::IndexComponents + 1] > 0)
      {
        first[j] = std::min(first[j], i);
        last[j] = i + 1;
        live[j] += static_cast<long long>(std::min(p, xEnd - (tile.X0 + i * p))) * rowHeight;
      }
    }
    allLive += live[j];
  }
  if (allLive == 0)
  {
    return;
  }
  this->WholeTileCost = RectangleCost(tile.Width, tile.Height, allLive);
  // Bands of consecutive rows with rays, each drawn as its bounding rectangle: the partition
  // of least cost (dynamic programming over the rows; rows without rays end a band).
  auto rect = [&](int j, int k, int a, int b) {
    return Rect{ tile.X0 + a * p, tile.Y0 + j * p, std::min(tile.X0 + b * p, xEnd),
      std::min(tile.Y0 + (k + 1) * p, yEnd) };
  };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(ny + 1, inf); // best[k]: rows [0, k) covered
  std::vector<int> from(ny + 1, 0);
  best[0] = 0.0;
  for (int k = 0; k < ny; ++k)
  {
    if (live[k] == 0)
    {
      best[k + 1] = best[k];
      from[k + 1] = -1; // an empty row: no band
      continue;
    }
    int a = nx, b = 0;
    long long pixels = 0;
    for (int j = k; j >= 0 && live[j] > 0; --j)
    {
      a = std::min(a, first[j]);
      b = std::max(b, last[j]);
      pixels += live[j];
      const Rect r = rect(j, k, a, b);
      const double c = best[j] + RectangleCost(r.X1 - r.X0, r.Y1 - r.Y0, pixels);
      if (c < best[k + 1])
      {
        best[k + 1] = c;
        from[k + 1] = j;
      }
    }
  }
  this->Cost = best[ny];
  if (!(this->Cost < this->WholeTileCost))
  {
    this->Rects.push_back({ tile.X0, tile.Y0, xEnd, yEnd });
    this->WholeTile = true;
    this->Cost = this->WholeTileCost;
    return;
  }
  for (int k = ny; k > 0;)
  {
    if (from[k] < 0)
    {
      --k;
      continue;
    }
    const int j = from[k];
    int a = nx, b = 0;
    for (int r = j; r < k; ++r)
    {
      a = std::min(a, first[r]);
      b = std::max(b, last[r]);
    }
    this->Rects.push_back(rect(j, k - 1, a, b));
    k = j;
  }
  std::reverse(this->Rects.begin(), this->Rects.end());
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
