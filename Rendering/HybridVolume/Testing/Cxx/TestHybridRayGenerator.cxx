// vtkHybridRayGenerator: packets of rays share one macro-cell traversal (on the dilated grid)
// and must never lose non-empty space: every sample a ray takes on its own exact traversal
// (packets of one pixel) lies inside the spans its packet gives it, for packet sizes 2, 4 and 8,
// in perspective and parallel views, with the packet bound refusing (and falling back to the
// whole depth) where rays part too far. Also: the skipping is real (packets skip most of the
// empty box), ListHoles lists every ray longer than the slab.
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkHybridMacroCellGrid.h"
#include "vtkHybridRayGenerator.h"
#include "vtkHybridScalarVolume.h"
#include "vtkHybridTransferFunctionTable.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkVolumeProperty.h"

#include <cmath>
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

// Sparse blobs in a 64^3 volume: lots of empty space between small non-empty islands.
vtkNew<vtkImageData> Blobs()
{
  vtkNew<vtkImageData> img;
  const int n = 64;
  img->SetDimensions(n, n, n);
  img->AllocateScalars(VTK_FLOAT, 1);
  float* v = static_cast<float*>(img->GetScalarPointer());
  const double centers[5][4] = { { 12, 15, 20, 5 }, { 40, 44, 30, 7 }, { 30, 20, 50, 4 },
    { 50, 12, 12, 3 }, { 22, 50, 42, 6 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        double value = 0.0;
        for (const auto& c : centers)
        {
          const double r = std::sqrt((i - c[0]) * (i - c[0]) + (j - c[1]) * (j - c[1]) + (k - c[2]) * (k - c[2]));
          value = std::max(value, 1.0 - r / c[3]);
        }
        v[(static_cast<size_t>(k) * n + j) * n + i] = static_cast<float>(value);
      }
  return img;
}

struct View
{
  double NDCToWorld[16];
  int Width, Height;
};

View MakeView(bool parallel, int size)
{
  vtkNew<vtkCamera> cam;
  cam->SetFocalPoint(31.5, 31.5, 31.5);
  cam->SetPosition(31.5 + 80, 31.5 - 110, 31.5 + 60);
  cam->SetViewUp(0, 0, 1);
  cam->SetViewAngle(35);
  cam->SetParallelProjection(parallel);
  cam->SetParallelScale(50);
  cam->SetClippingRange(20, 400);
  vtkNew<vtkMatrix4x4> m;
  m->DeepCopy(cam->GetCompositeProjectionTransformMatrix(1.0, -1, 1));
  m->Invert();
  View v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      v.NDCToWorld[4 * r + c] = m->GetElement(r, c);
  v.Width = v.Height = size;
  return v;
}

// Whether point q lies on one of the segments (8 floats each), within a tolerance.
bool Covered(const float q[3], const std::vector<float>& segs, double tol)
{
  for (size_t s = 0; s + 7 < segs.size(); s += 8)
  {
    const float* g = &segs[s];
    double a[3], d[3], dd = 0.0, dot = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      a[k] = g[k] - 0.5 * g[4 + k]; // the segment's front (steps sample their midpoints)
      d[k] = g[3] * g[4 + k];
      dd += d[k] * d[k];
      dot += (q[k] - a[k]) * d[k];
    }
    const double t = dd > 0 ? dot / dd : 0.0;
    double dist2 = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      const double e = a[k] + t * d[k] - q[k];
      dist2 += e * e;
    }
    const double len = std::sqrt(dd);
    if (t * len >= -tol && (t - 1.0) * len <= tol && dist2 <= tol * tol)
    {
      return true;
    }
  }
  return false;
}
}

int main()
{
  vtkNew<vtkImageData> img = Blobs();
  vtkNew<vtkHybridScalarVolume> volume;
  volume->Update(img);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 1, 1, 1);
  color->AddRGBPoint(1, 1, 1, 1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.2, 0.0);
  opacity->AddPoint(1.0, 0.5);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  vtkNew<vtkHybridTransferFunctionTable> table;
  table->Update(property, volume->GetRange());
  vtkNew<vtkHybridMacroCellGrid> grid;
  grid->SetBlockSize(8);
  grid->UpdateRanges(volume);
  grid->Classify(table, vtkHybridMacroCellGrid::OPACITY);
  Check(grid->GetNumberOfNonEmptyBlocks() < grid->GetNumberOfBlocks() / 2, "the volume is mostly empty");
  {
    // The shaders find a pixel's packet with a shift: packet edges are powers of two.
    vtkNew<vtkHybridRayGenerator> g;
    bool powers = true;
    const int asked[] = { -3, 0, 1, 2, 3, 5, 6, 7, 8, 9, 100 };
    const int given[] = { 1, 1, 1, 2, 2, 4, 4, 4, 8, 8, 8 };
    for (int k = 0; k < 11; ++k)
    {
      g->SetPacketSize(asked[k]);
      powers = powers && g->GetPacketSize() == given[k];
    }
    Check(powers, "packet sizes are clamped to [1, 8] and rounded down to a power of two");
  }

  const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  const double box[6] = { 0, 63, 0, 63, 0, 63 };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    for (int size : { 96, 24 }) // 24 pixels: wide packets, some refused
    {
      const View view = MakeView(parallel != 0, size);
      auto generator = [&](int packet) {
        vtkNew<vtkHybridRayGenerator> g;
        g->SetViewport(view.Width, view.Height);
        g->SetNDCToWorld(view.NDCToWorld);
        g->SetWorldToIndex(identity);
        g->SetVolumeBox(box);
        g->SetGrid(grid);
        g->SetSampleDistance(0.5);
        g->SetSlabSteps(1 << 20);
        g->SetPacketSize(packet);
        return g;
      };
      vtkHybridRayTile exactTile;
      exactTile.X0 = exactTile.Y0 = 0;
      exactTile.Width = exactTile.Height = size;
      auto exact = generator(1);
      exact->Generate(exactTile);
      for (int trim = 0; trim < 2; ++trim)
      for (int packet : { 2, 4, 8 })
      {
        vtkHybridRayTile tile;
        tile.X0 = tile.Y0 = 0;
        tile.Width = tile.Height = size;
        auto g = generator(packet);
        g->SetTrim(trim != 0);
        g->Generate(tile);
        long long samples = 0, missed = 0;
        double packetSteps = 0.0, ownSteps = 0.0;
        std::vector<float> mine, own;
        for (int y = 0; y < size; ++y)
          for (int x = 0; x < size; ++x)
          {
            own.clear();
            mine.clear();
            ownSteps += exact->PixelSegments(exactTile, x, y, own);
            packetSteps += g->PixelSegments(tile, x, y, mine);
            for (size_t s = 0; s + 7 < own.size(); s += 8)
            {
              for (int k = 0; k < static_cast<int>(own[s + 3]); ++k)
              {
                const float q[3] = { own[s] + k * own[s + 4], own[s + 1] + k * own[s + 5],
                  own[s + 2] + k * own[s + 6] };
                ++samples;
                missed += Covered(q, mine, 0.6) ? 0 : 1;
              }
            }
          }
        const std::string what = std::string(parallel ? "parallel" : "perspective") + " " +
          std::to_string(size) + "^2, packets of " + std::to_string(packet) +
          (trim ? ", trimmed" : "");
        Check(samples > 0 && missed == 0,
          what + ": every exact sample covered (" + std::to_string(samples) + " samples, " +
            std::to_string(missed) + " missed; " + std::to_string(tile.RefusedPackets) + " of " +
            std::to_string(tile.Packets) + " packets refused)");
        if (size == 96 && packet == 4 && trim)
        {
          Check(tile.RefusedPackets == 0, what + ": no packet refused at this size");
          Check(tile.PlannedSamples < 0.5 * tile.BoxSamples,
            what + ": packets skip most of the box (" + std::to_string(tile.PlannedSamples) +
              " of " + std::to_string(tile.BoxSamples) + " steps)");
          // The dilated grid adds up to a block at each end of a span; trimming takes most of
          // it back (these blobs are a block or two wide: the worst case for dilation).
          Check(packetSteps < 2.5 * ownSteps,
            what + ": and cost few steps more than exact rays (" +
              std::to_string(packetSteps / ownSteps) + "x)");
        }
      }
      if (size == 24)
      {
        // A packet too wide for one traversal is refused, never wrong.
        vtkHybridRayTile tile;
        tile.X0 = tile.Y0 = 0;
        tile.Width = tile.Height = size;
        auto g = generator(8);
        g->Generate(tile);
        std::cout << "  " << size << "^2 packets of 8: " << tile.RefusedPackets << " of "
                  << tile.Packets << " refused\n";
      }
    }
  }

  // ListHoles: with a short slab every long ray is listed.
  {
    const View view = MakeView(false, 48);
    vtkNew<vtkHybridRayGenerator> g;
    g->SetViewport(view.Width, view.Height);
    g->SetNDCToWorld(view.NDCToWorld);
    g->SetWorldToIndex(identity);
    g->SetVolumeBox(box);
    g->SetGrid(grid);
    g->SetSampleDistance(0.5);
    g->SetSlabSteps(8);
    g->SetPacketSize(4);
    vtkHybridRayTile tile;
    tile.X0 = tile.Y0 = 0;
    tile.Width = tile.Height = 48;
    g->Generate(tile);
    g->ListHoles(tile);
    long long longer = 0, listed = 0;
    std::vector<float> segs;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
      {
        segs.clear();
        if (g->PixelSegments(tile, x, y, segs) > 8)
        {
          ++longer;
          bool found = false;
          for (const vtkHybridHoleRay& h : tile.Holes)
            found = found || (h.X == x && h.Y == y);
          listed += found ? 1 : 0;
        }
      }
    Check(longer > 0 && listed == longer && tile.HolesExact,
      "every ray longer than the slab is a listed hole (" + std::to_string(listed) + " of " +
        std::to_string(longer) + ")");
  }
  if (Failures)
  {
    std::cout << "FAILED (" << Failures << " failures)\n";
    return 1;
  }
  std::cout << "all passed\n";
  return 0;
}
