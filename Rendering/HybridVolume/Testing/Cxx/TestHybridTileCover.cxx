// vtkHybridTileCover on synthetic tiles: a filled tile is the whole tile, an empty one has no
// rectangle; on random patterns at packet sizes 1 to 8 and tiles whose edge is not a multiple of
// the packet, every pixel of a packet with rays is covered exactly once by disjoint rectangles
// inside the tile, at no more than the whole tile's cost; the partition into bands is the
// cheapest of all partitions (brute force on small tiles); a disk is a few bands around it,
// a blob in a corner its bounding rectangle, stripes one block high the whole tile (their
// diagonals would cost more than the dead rows); the triangles cover the same pixels (area) and
// map the ray grid to [-1, 1] and [0, 1].
#include "vtkHybridTileCover.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

bool Live(const vtkHybridRayTile& t, int i, int j)
{
  return t.Index[(static_cast<size_t>(j) * t.PacketsX + i) * vtkHybridRayTile::IndexComponents + 1] > 0;
}

// Every pixel of a live packet covered exactly once, nothing outside the tile, no overlap.
bool CoversLive(const vtkHybridRayTile& t, const vtkHybridTileCover& c, std::string& why)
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
  long long covered = 0;
  for (int y = 0; y < t.Height; ++y)
  {
    for (int x = 0; x < t.Width; ++x)
    {
      const int h = hits[static_cast<size_t>(y) * t.Width + x];
      covered += h;
      if (h > 1 || (h == 0 && Live(t, x / t.PacketSize, y / t.PacketSize)))
      {
        why = "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") covered " +
          std::to_string(h) + " times";
        return false;
      }
    }
  }
  if (c.GetPixels() != covered)
  {
    why = "GetPixels " + std::to_string(c.GetPixels()) + " != " + std::to_string(covered);
    return false;
  }
  return true;
}

// The cheapest partition of the rows into bands, by trying all of them (rows without rays end
// a band), or the whole tile when that costs no more.
double BruteForceCost(const vtkHybridRayTile& t)
{
  const int ny = t.PacketsY, p = t.PacketSize;
  long long all = 0;
  std::vector<long long> live(ny, 0);
  std::vector<int> first(ny, t.PacketsX), last(ny, 0);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < t.PacketsX; ++i)
    {
      if (Live(t, i, j))
      {
        live[j] += static_cast<long long>(std::min(p, t.Width - i * p)) * std::min(p, t.Height - j * p);
        first[j] = std::min(first[j], i);
        last[j] = i + 1;
      }
    }
    all += live[j];
  }
  double best = std::numeric_limits<double>::infinity();
  for (unsigned cuts = 0; cuts < (1u << (ny - 1)); ++cuts) // bit j: a band ends after row j
  {
    double cost = 0.0;
    for (int j = 0; j < ny;)
    {
      if (live[j] == 0)
      {
        ++j;
        continue;
      }
      int k = j, a = first[j], b = last[j];
      long long pixels = live[j];
      while (k + 1 < ny && live[k + 1] > 0 && !(cuts & (1u << k)))
      {
        ++k;
        a = std::min(a, first[k]);
        b = std::max(b, last[k]);
        pixels += live[k];
      }
      const int w = std::min(b * p, t.Width) - a * p, h = std::min((k + 1) * p, t.Height) - j * p;
      cost += vtkHybridTileCover::RectangleCost(w, h, pixels);
      j = k + 1;
    }
    best = std::min(best, cost);
  }
  return std::min(best, vtkHybridTileCover::RectangleCost(t.Width, t.Height, all));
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

  std::cout << "random packet patterns\n";
  uint32_t seed = 12345u;
  auto random = [&seed]() {
    seed = seed * 1664525u + 1013904223u;
    return seed >> 8;
  };
  bool allCovered = true, allTriangles = true, allCheaper = true, allOptimal = true;
  std::string why;
  for (int p : { 1, 2, 4, 8 })
  {
    for (int w : { 8, 30, 64 })
    {
      for (int fill : { 10, 50, 90 })
      {
        for (int h : { 37, 18 })
        {
          std::vector<int> live;
          const int nx = (w + p - 1) / p, ny = (h + p - 1) / p;
          for (int k = 0; k < nx * ny; ++k)
          {
            // Clusters, as volumes make them: a packet near a live one is likelier live.
            const bool left = k % nx > 0 && live[k - 1], below = k >= nx && live[k - nx];
            const int chance = fill + (left || below ? 40 : 0);
            live.push_back(static_cast<int>(random() % 100) < chance ? 1 : 0);
          }
          const vtkHybridRayTile t =
            MakeTile(16, 48, w, h, p, [&](int i, int j) { return live[j * nx + i] != 0; });
          cover.Build(t);
          const std::string what = "packet " + std::to_string(p) + ", " + std::to_string(w) +
            " x " + std::to_string(h) + ", fill " + std::to_string(fill) + ": ";
          if (!CoversLive(t, cover, why))
          {
            allCovered = false;
            std::cout << "    " << what << why << "\n";
          }
          if (cover.GetCost() > cover.GetWholeTileCost() + 1e-9)
          {
            allCheaper = false;
            std::cout << "    " << what << "cost " << cover.GetCost() << " > whole tile "
                      << cover.GetWholeTileCost() << "\n";
          }
          if (ny <= 12)
          {
            const double brute = BruteForceCost(t);
            if (std::fabs(brute - cover.GetCost()) > 1e-9 * (1.0 + brute))
            {
              allOptimal = false;
              std::cout << "    " << what << "cost " << cover.GetCost() << ", cheapest " << brute
                        << "\n";
            }
          }
          std::vector<float> v;
          const int n = cover.Triangles(96, 100, v);
          bool inRange = false;
          const double area = TriangleArea(v, 96, 100, inRange);
          if (n != 6 * static_cast<int>(cover.GetRects().size()) || !inRange ||
            std::fabs(area - static_cast<double>(cover.GetPixels())) > 1e-3 * (1.0 + area))
          {
            allTriangles = false;
            std::cout << "    " << what << n << " vertices, area " << area << " for "
                      << cover.GetPixels() << " pixels\n";
          }
        }
      }
    }
  }
  Check(allCovered, "every pixel of a packet with rays is covered once by disjoint rectangles "
                    "inside the tile (72 random tiles)");
  Check(allCheaper, "never dearer than the whole tile");
  Check(allOptimal, "the cheapest partition into bands (brute force over the tiles of at most 12 rows)");
  Check(allTriangles,
    "two triangles a rectangle, of the rectangles' area, in [-1, 1] and [0, 1] of the grid");

  std::cout << "shapes\n";
  // A disk of packets in a larger tile (a head in its screen rectangle): a few bands around it
  // (here one: splitting off its corners would cost more diagonals than the dead pixels they hold).
  const vtkHybridRayTile disk = MakeTile(0, 0, 160, 160, 4, [](int i, int j) {
    const double dx = i + 0.5 - 20.0, dy = j + 0.5 - 20.0;
    return dx * dx + dy * dy < 14.0 * 14.0;
  });
  cover.Build(disk);
  std::string diskWhy;
  long long diskLive = 0;
  for (int j = 0; j < disk.PacketsY; ++j)
    for (int i = 0; i < disk.PacketsX; ++i)
      diskLive += Live(disk, i, j) ? 16 : 0;
  const long long dead = 160LL * 160 - diskLive, deadCovered = cover.GetPixels() - diskLive;
  Check(CoversLive(disk, cover, diskWhy) && !cover.IsWholeTile() &&
      cover.GetRects().size() <= 10 && deadCovered < dead / 3,
    "a disk: " + std::to_string(cover.GetRects().size()) + " bands, " +
      std::to_string(deadCovered) + " of " + std::to_string(dead) + " pixels without rays covered");
  const vtkHybridRayTile corner = MakeTile(64, 0, 64, 64, 4, [](int i, int j) {
    return i >= 10 && i < 14 && j >= 1 && j < 5 && !(i == 10 && j == 1);
  });
  cover.Build(corner);
  Check(cover.GetRects().size() == 1 && cover.GetRects()[0].X0 == 104 &&
      cover.GetRects()[0].Y0 == 4 && cover.GetRects()[0].X1 == 120 && cover.GetRects()[0].Y1 == 20,
    "a blob in a corner: its bounding rectangle");
  const vtkHybridRayTile stripes = MakeTile(0, 0, 64, 64, 4, [](int, int j) { return j % 2 == 0; });
  cover.Build(stripes);
  Check(cover.IsWholeTile() && cover.GetRects().size() == 1,
    "stripes one block high: the whole tile (8 diagonals would cost more than the dead rows)");

  std::cout << (Failures ? "FAILED" : "passed") << "\n";
  return Failures ? 1 : 0;
}
