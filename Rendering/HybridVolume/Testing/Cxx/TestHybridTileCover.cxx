// vtkHybridTileCover on synthetic tiles: a filled tile is one rectangle (the whole tile), an
// empty one none; on random and disk-shaped packet patterns, at packet sizes 1 to 8 and tiles
// whose edge is not a multiple of the packet, every pixel of a packet with rays is covered
// exactly once and no other pixel is; rows of packets with the same runs share rectangles;
// the triangles cover the same pixels (area) and map the ray grid to [-1, 1] and [0, 1].
#include "vtkHybridTileCover.h"

#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// A tile at (x0, y0) of w x h pixels, packets of p pixels; live(i, j) says which have spans.
template <typename Live>
vtkHybridRayTile MakeTile(int x0, int y0, int w, int h, int p, Live live)
{
  vtkHybridRayTile t;
  t.X0 = x0;
  t.Y0 = y0;
  t.Width = w;
  t.Height = h;
  t.PacketSize = p;
  t.PacketsX = (w + p - 1) / p;
  t.PacketsY = (h + p - 1) / p;
  t.Index.assign(static_cast<size_t>(t.PacketsX) * t.PacketsY * vtkHybridRayTile::IndexComponents, 0);
  for (int j = 0; j < t.PacketsY; ++j)
  {
    for (int i = 0; i < t.PacketsX; ++i)
    {
      const size_t k = (static_cast<size_t>(j) * t.PacketsX + i) * vtkHybridRayTile::IndexComponents;
      t.Index[k + 1] = live(i, j) ? 1 + (i + j) % 3 : 0; // spans
      t.Index[k] = static_cast<int32_t>(k);                // first span (not looked at)
    }
  }
  return t;
}

// Every pixel of a live packet covered once, every other pixel not at all.
bool CoversExactly(const vtkHybridRayTile& t, const vtkHybridTileCover& c, std::string& why)
{
  std::vector<int> hits(static_cast<size_t>(t.Width) * t.Height, 0);
  for (const auto& r : c.GetRects())
  {
    if (r.X0 < t.X0 || r.Y0 < t.Y0 || r.X1 > t.X0 + t.Width || r.Y1 > t.Y0 + t.Height ||
      r.X0 >= r.X1 || r.Y0 >= r.Y1)
    {
      why = "a rectangle outside the tile or empty";
      return false;
    }
    for (int y = r.Y0; y < r.Y1; ++y)
    {
      for (int x = r.X0; x < r.X1; ++x)
      {
        ++hits[static_cast<size_t>(y - t.Y0) * t.Width + (x - t.X0)];
      }
    }
  }
  long long livePixels = 0;
  for (int y = 0; y < t.Height; ++y)
  {
    for (int x = 0; x < t.Width; ++x)
    {
      const int i = x / t.PacketSize, j = y / t.PacketSize;
      const bool live =
        t.Index[(static_cast<size_t>(j) * t.PacketsX + i) * vtkHybridRayTile::IndexComponents + 1] > 0;
      livePixels += live ? 1 : 0;
      const int h = hits[static_cast<size_t>(y) * t.Width + x];
      if (h != (live ? 1 : 0))
      {
        why = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") covered " +
          std::to_string(h) + " times, its packet " + (live ? "has" : "has no") + " rays";
        return false;
      }
    }
  }
  if (c.GetPixels() != livePixels)
  {
    why = "GetPixels " + std::to_string(c.GetPixels()) + " != " + std::to_string(livePixels);
    return false;
  }
  return true;
}

// Twice the signed area of the triangles, in pixels (from the texture coordinates).
double TriangleArea(const std::vector<float>& v, int width, int height, bool& inRange)
{
  double area = 0.0;
  inRange = true;
  for (size_t k = 0; k + 12 <= v.size(); k += 12)
  {
    const double ax = v[k + 2] * width, ay = v[k + 3] * height;
    const double bx = v[k + 6] * width, by = v[k + 7] * height;
    const double cx = v[k + 10] * width, cy = v[k + 11] * height;
    area += 0.5 * ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay));
    for (size_t q = k; q < k + 12; q += 4)
    {
      inRange = inRange && std::fabs(v[q] - (2.0f * v[q + 2] - 1.0f)) < 1e-6f &&
        std::fabs(v[q + 1] - (2.0f * v[q + 3] - 1.0f)) < 1e-6f && v[q + 2] >= 0.0f &&
        v[q + 2] <= 1.0f && v[q + 3] >= 0.0f && v[q + 3] <= 1.0f;
    }
  }
  return area;
}
}

int main()
{
  vtkHybridTileCover cover;

  std::cout << "a filled tile and an empty one\n";
  {
    const vtkHybridRayTile full = MakeTile(64, 128, 64, 64, 4, [](int, int) { return true; });
    cover.Build(full);
    Check(cover.IsWholeTile() && cover.GetRects().size() == 1 && cover.GetPixels() == 64 * 64,
      "a tile whose packets all have rays is one rectangle, the whole tile");
    const vtkHybridRayTile edge = MakeTile(0, 0, 30, 13, 4, [](int, int) { return true; });
    cover.Build(edge);
    Check(cover.IsWholeTile() && cover.GetPixels() == 30 * 13,
      "so is a filled 30 x 13 tile of 4-pixel packets (the last ones cut by the tile)");
    const vtkHybridRayTile none = MakeTile(0, 0, 64, 64, 4, [](int, int) { return false; });
    cover.Build(none);
    std::vector<float> v;
    Check(cover.GetRects().empty() && !cover.IsWholeTile() && cover.Triangles(64, 64, v) == 0,
      "a tile without rays has no rectangle and no triangle");
  }

  std::cout << "random and disk-shaped packet patterns\n";
  uint32_t seed = 12345u;
  auto random = [&seed]() {
    seed = seed * 1664525u + 1013904223u;
    return seed >> 8;
  };
  bool allExact = true, allTriangles = true;
  std::string why;
  for (int p : { 1, 2, 4, 8 })
  {
    for (int w : { 8, 30, 64 })
    {
      for (int fill : { 10, 50, 90 })
      {
        std::vector<int> live;
        const int nx = (w + p - 1) / p, ny = (37 + p - 1) / p;
        for (int k = 0; k < nx * ny; ++k)
        {
          live.push_back(static_cast<int>(random() % 100) < fill ? 1 : 0);
        }
        const vtkHybridRayTile t =
          MakeTile(16, 48, w, 37, p, [&](int i, int j) { return live[j * nx + i] != 0; });
        cover.Build(t);
        if (!CoversExactly(t, cover, why))
        {
          allExact = false;
          std::cout << "    packet " << p << ", width " << w << ", fill " << fill << ": " << why
                    << "\n";
        }
        std::vector<float> v;
        const int n = cover.Triangles(96, 100, v);
        bool inRange = false;
        const double area = TriangleArea(v, 96, 100, inRange);
        if (n != 6 * static_cast<int>(cover.GetRects().size()) || !inRange ||
          std::fabs(area - static_cast<double>(cover.GetPixels())) > 1e-3 * (1.0 + area))
        {
          allTriangles = false;
          std::cout << "    packet " << p << ", width " << w << ", fill " << fill << ": " << n
                    << " vertices, area " << area << " for " << cover.GetPixels() << " pixels\n";
        }
      }
    }
  }
  Check(allExact,
    "every pixel of a packet with rays is covered once, no other pixel (36 random tiles)");
  Check(allTriangles,
    "two triangles a rectangle, of the rectangles' area, in [-1, 1] and [0, 1] of the grid");

  // A disk of packets (what a head looks like): its rows' runs change slowly, and rows with the
  // same run share a rectangle.
  const vtkHybridRayTile disk = MakeTile(0, 0, 128, 128, 4, [](int i, int j) {
    const double dx = i + 0.5 - 16.0, dy = j + 0.5 - 16.0;
    return dx * dx + dy * dy < 12.0 * 12.0;
  });
  cover.Build(disk);
  std::string diskWhy;
  Check(CoversExactly(disk, cover, diskWhy), "a disk of packets is covered exactly " + diskWhy);
  Check(cover.GetRects().size() < 24,
    "its 24 rows of packets need fewer than 24 rectangles (" +
      std::to_string(cover.GetRects().size()) + ")");
  const vtkHybridRayTile columns = MakeTile(0, 0, 64, 64, 4, [](int i, int) { return i % 4 != 0; });
  cover.Build(columns);
  Check(cover.GetRects().size() == 4, "columns of packets: one rectangle a column (" +
      std::to_string(cover.GetRects().size()) + ")");

  std::cout << (Failures ? "FAILED" : "passed") << "\n";
  return Failures ? 1 : 0;
}
