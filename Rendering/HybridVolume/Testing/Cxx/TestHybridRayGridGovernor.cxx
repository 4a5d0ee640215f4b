// vtkHybridRayGridGovernor on synthetic frame costs reported two frames late (as GPU timer
// queries are): its ladder of distances and their clamping, the finest grid for a still render
// whatever it costs, the current grid while nothing is measured, the finest grid that fits the
// allotted time (reached from either side and then kept, frame after frame), no climb to a
// finer grid that would only just fit, a finer grid again once the scene gets cheaper, and
// reports it must ignore (unknown frames, NaN, discarded frames).
#include "vtkHybridRayGridGovernor.h"
#include "vtkNew.h"

#include <cmath>
#include <deque>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// `frames` frames allotted `seconds` each; cost(d) is the cost of a frame at distance d,
// reported `delay` frames later. Returns the distances chosen, frame after frame.
std::vector<double> Run(vtkHybridRayGridGovernor* g, long long& id, int frames, double seconds,
  const std::function<double(double)>& cost, std::deque<std::pair<long long, double>>& pending,
  int delay = 2)
{
  std::vector<double> chosen;
  for (int f = 0; f < frames; ++f)
  {
    ++id;
    while (!pending.empty() && pending.front().first <= id - delay)
    {
      g->Report(pending.front().first, pending.front().second);
      pending.pop_front();
    }
    const double d = g->Choose(id, seconds);
    chosen.push_back(d);
    pending.emplace_back(id, cost(d));
  }
  return chosen;
}

bool AllEqual(const std::vector<double>& v, size_t from, double value)
{
  for (size_t i = from; i < v.size(); ++i)
  {
    if (v[i] != value)
    {
      return false;
    }
  }
  return from < v.size();
}

std::string Ladder(vtkHybridRayGridGovernor* g)
{
  std::string s;
  for (double d : g->GetLadder())
  {
    s += (s.empty() ? "" : " ") + std::to_string(d).substr(0, 4);
  }
  return s;
}
}

int main()
{
  {
    vtkNew<vtkHybridRayGridGovernor> g;
    Check(Ladder(g) == "1.00 1.50 2.00 3.00 4.00 6.00 8.00 10.0",
      "default ladder 1 .. 10 (" + Ladder(g) + ")");
    g->SetDistanceRange(0.25, 100.0);
    Check(g->GetMinimumDistance() == 1.0 && g->GetMaximumDistance() == 32.0,
      "the range is clamped to [1, 32]");
    g->SetDistanceRange(2.5, 5.0);
    Check(Ladder(g) == "2.50 3.00 4.00 5.00",
      "a range between the rungs keeps its ends (" + Ladder(g) + ")");
    g->SetDistanceRange(4.0, 2.0);
    Check(Ladder(g) == "4.00", "a maximum below the minimum is raised to it");
    g->SetDistanceRange(std::nan(""), 3.0);
    Check(g->GetMinimumDistance() == 1.0, "a NaN minimum is 1");
  }

  // A frame costs 2 ms plus 200 ms of rays at a ray per pixel: 202 ms at d = 1, 52 at 2, 24.2
  // at 3, 14.5 at 4.
  const auto heavy = [](double d) { return 2.0 + 200.0 / (d * d); };
  {
    vtkNew<vtkHybridRayGridGovernor> g;
    std::deque<std::pair<long long, double>> pending;
    long long id = 0;
    auto v = Run(g, id, 10, 1e4, heavy, pending);
    Check(AllEqual(v, 0, 1.0),
      "a still render (10^4 s allotted) gets a ray per pixel, 202 ms or not");
    v = Run(g, id, 1, 1.0, heavy, pending);
    Check(v[0] == 1.0, "one second allotted is a still render too");

    // Interaction at 30 frames a second: 33.3 ms. d = 3 is the finest grid that fits.
    v = Run(g, id, 60, 1.0 / 30, heavy, pending);
    Check(v[0] > 1.0,
      "the first interactive frame already thins the rays (d = " + std::to_string(v[0]) + ")");
    Check(AllEqual(v, 10, 3.0), "it settles at d = 3 (24.2 ms) within 10 frames and stays there");
    v = Run(g, id, 1, 1e4, heavy, pending);
    Check(v[0] == 1.0, "the interaction ends: the next frame has a ray per pixel");

  }
  {
    // Allotted 53 ms after still frames: d = 2 (52 ms) fits. From d = 1 the estimate of d = 2
    // (202 / 4 = 50.5) fits: it goes there and stays (52 <= 53).
    vtkNew<vtkHybridRayGridGovernor> g;
    std::deque<std::pair<long long, double>> pending;
    long long id = 0;
    Run(g, id, 5, 1e4, heavy, pending);
    auto v = Run(g, id, 40, 0.053, heavy, pending);
    Check(AllEqual(v, 0, 2.0), "coming from d = 1 with 53 ms it goes to d = 2 (52 ms) and stays");
    // From d = 3 (after a frame allotted 30 ms) it does not climb back to d = 2, which would
    // only just fit: a finer grid must fit in 80 % of the allotted time.
    Run(g, id, 20, 0.030, heavy, pending);
    Check(g->GetDistance() == 3.0, "allotted 30 ms it is at d = 3");
    v = Run(g, id, 40, 0.053, heavy, pending);
    Check(AllEqual(v, 0, 3.0),
      "allotted 53 ms again it stays at d = 3: 52 ms is more than 80 % of 53");
  }
  {
    vtkNew<vtkHybridRayGridGovernor> g;
    std::deque<std::pair<long long, double>> pending;
    long long id = 0;
    const auto huge = [](double d) { return 5000.0 / (d * d); };
    auto v = Run(g, id, 6, 1.0, huge, pending);
    Check(AllEqual(v, 0, 1.0), "one second allotted is a still render, though a frame costs 5 s");
    v = Run(g, id, 1, 0.999, huge, pending);
    Check(v[0] > 1.0, "just under a second it is not (d = " + std::to_string(v[0]) + ")");
  }
  {
    // The scene gets cheaper (the user zooms out): once the finer grid's own measurement is
    // older than RecentFrames, the estimate from the current grid's cost lets it refine.
    vtkNew<vtkHybridRayGridGovernor> g;
    std::deque<std::pair<long long, double>> pending;
    long long id = 0;
    Run(g, id, 40, 1.0 / 30, heavy, pending);
    Check(g->GetDistance() == 3.0, "at d = 3 before the change");
    const auto light = [](double d) { return 1.0 + 50.0 / (d * d); }; // 51 ms at 1, 23.2 at 1.5
    auto v = Run(g, id, 80, 1.0 / 30, light, pending);
    Check(AllEqual(v, 40, 1.5),
      "after the scene got cheaper it refines to d = 1.5 (23.2 ms) and stays");
  }
  {
    vtkNew<vtkHybridRayGridGovernor> g;
    Check(g->Choose(1, 0.001) == 1.0, "nothing measured: the current (finest) grid");
    g->Report(7, 5.0);
    Check(g->Estimate(0, 2) < 0.0, "a report of a frame it did not choose is ignored");
    g->Report(1, std::nan(""));
    Check(g->Estimate(0, 2) < 0.0, "a NaN cost is ignored");
    g->Choose(2, 0.001);
    g->Discard(2);
    g->Report(2, 500.0);
    Check(g->Estimate(0, 3) < 0.0, "a discarded frame's cost is ignored");
    g->Choose(3, 0.001);
    g->Report(3, 500.0);
    Check(g->Estimate(0, 4) == 500.0 && std::fabs(g->Estimate(2, 4) - 125.0) < 1e-9,
      "a rung's own cost, and another's scaled by the ray count (d = 2: a quarter)");
    Check(g->Choose(4, 0.001) == 10.0, "nothing fits 1 ms: the coarsest grid");
  }
  std::cout << (Failures ? "FAILED" : "passed") << "\n";
  return Failures ? 1 : 0;
}
