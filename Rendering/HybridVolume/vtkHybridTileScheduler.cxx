#include "vtkHybridTileScheduler.h"

#include "vtkHybridCPUCompositor.h"
#include "vtkHybridHolePredictor.h"
#include "vtkHybridRayCastPasses.h"
#include "vtkHybridRayGenerator.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <chrono>

vtkStandardNewMacro(vtkHybridTileScheduler);

vtkHybridTileScheduler::vtkHybridTileScheduler() = default;
vtkHybridTileScheduler::~vtkHybridTileScheduler() = default;

namespace
{
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}

//------------------------------------------------------------------------------
bool vtkHybridTileScheduler::Run(vtkOpenGLRenderWindow* win, vtkHybridRayGenerator* generator,
  vtkHybridHolePredictor* predictor, vtkHybridRayCastPasses* passes, const int rect[4],
  int tileSize, bool predict, bool synchronize, Result& r)
{
  this->Error.clear();
  const int w = rect[2] - rect[0], h = rect[3] - rect[1];
  // Tiles are whole packets (the rectangle's origin is a multiple of the packet size).
  const int p = generator->GetPacketSize();
  const int tw = tileSize > 0 ? std::min((tileSize + p - 1) / p * p, w) : w;
  const int th = tileSize > 0 ? std::min((tileSize + p - 1) / p * p, h) : h;
  const int nx = (w + tw - 1) / tw, ny = (h + th - 1) / th;
  this->Tiles.resize(static_cast<size_t>(nx) * ny);
  this->Slots.assign(this->Tiles.size(), -1);
  for (int ty = 0; ty < ny; ++ty)
  {
    for (int tx = 0; tx < nx; ++tx)
    {
      vtkHybridRayTile& tile = this->Tiles[static_cast<size_t>(ty) * nx + tx];
      tile.X0 = rect[0] + tx * tw;
      tile.Y0 = rect[1] + ty * th;
      tile.Width = std::min(tw, rect[2] - tile.X0);
      tile.Height = std::min(th, rect[3] - tile.Y0);
    }
  }
  r.Tiles = static_cast<int>(this->Tiles.size());

  auto predictTile = [&](int i) {
    const Clock::time_point t0 = Clock::now();
    vtkHybridRayTile& tile = this->Tiles[i];
    if (predict && tile.HasHoleCandidates())
    {
      generator->ListHoles(tile); // the rays the prediction is about
      r.PredictedSaturated += predictor->Predict(tile);
      r.Predicted = true;
    }
    else
    {
      tile.PredictedSaturated.assign(tile.Holes.size(), 0);
    }
    r.HolePredictionMs += Ms(t0, Clock::now());
  };

  int pending = -1; // the drawn tile whose prediction is still to do
  for (size_t i = 0; i < this->Tiles.size(); ++i)
  {
    vtkHybridRayTile& tile = this->Tiles[i];
    Clock::time_point t = Clock::now();
    generator->Generate(tile);
    r.RayDeterminationMs += Ms(t, Clock::now());
    if (tile.Packets == 0)
    {
      tile.PredictedSaturated.clear();
      continue; // no GPU draw for a tile that no ray enters
    }
    if (this->CPUCompositor)
    {
      // The tile's colours from the CPU, into the resolved state: no slab, nothing to predict.
      t = Clock::now();
      r.CPUSamples += this->CPUCompositor->Composite(tile, this->Colors);
      ++r.TilesDrawn;
      if (!passes->WriteResolvedTile(win, tile, this->Colors))
      {
        this->Error = passes->GetError();
        return false;
      }
      r.CPUCompositingMs += Ms(t, Clock::now());
      tile.PredictedSaturated.clear();
      continue;
    }
    if (pending >= 0 && passes->IsSlabFinished(this->Slots[pending]))
    {
      ++r.GPUIdleTiles; // the GPU ran dry while the CPU prepared this tile
    }
    t = Clock::now();
    const int slot = r.TilesDrawn++;
    const bool direct = this->Direct && (this->AllTilesDirect || !tile.HasHoleCandidates());
    if (!passes->DrawSlab(win, tile, slot, direct, this->ViewportOrigin))
    {
      this->Error = passes->GetError();
      return false;
    }
    this->Slots[i] = slot;
    r.SlabMs += Ms(t, Clock::now());
    if (synchronize)
    {
      t = Clock::now();
      passes->Finish(win);
      r.SynchronizeMs += Ms(t, Clock::now());
    }
    if (pending >= 0)
    {
      predictTile(pending);
    }
    pending = static_cast<int>(i);
  }
  if (pending >= 0)
  {
    predictTile(pending);
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkHybridTileScheduler::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Tiles: " << this->Tiles.size() << "\n";
}
