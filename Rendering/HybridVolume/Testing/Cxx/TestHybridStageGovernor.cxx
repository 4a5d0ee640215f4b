// vtkHybridStageGovernor on synthetic frame costs: it keeps the cheaper arm of a knob, measures
// arms in ABBA order with late-arriving costs, re-measures noise instead of deciding on it,
// switches only on a win in every pair, explores again after Invalidate() but not because frames pass under a moving camera,
// ignores a frame's one-time cost it is told to Discard(), and leaves a knob that does not apply off.
#include "vtkHybridStageGovernor.h"
#include "vtkNew.h"

#include <cmath>
#include <deque>
#include <functional>
#include <iostream>
#include <string>
#include <utility>

namespace
{
int Failures = 0;
void Check(bool ok, const std::string& what)
{
  std::cout << (ok ? "  ok: " : "  FAILED: ") << what << "\n";
  Failures += ok ? 0 : 1;
}

// Runs `frames` frames: cost(frame, arms) gives each frame's cost, reported `delay` frames later
// (as GPU timer queries are). Returns the arms of the last frame.
std::vector<bool> Run(vtkHybridStageGovernor* g, long long& id, int frames,
  const std::vector<bool>& eligible, const std::function<double(long long, const std::vector<bool>&)>& cost,
  int delay = 2, std::vector<std::vector<bool>>* history = nullptr)
{
  std::deque<std::pair<long long, double>> pending;
  std::vector<bool> arms;
  for (int f = 0; f < frames; ++f)
  {
    ++id;
    while (!pending.empty() && pending.front().first <= id - delay)
    {
      g->Report(pending.front().first, pending.front().second);
      pending.pop_front();
    }
    arms = g->Decide(id, eligible);
    if (history)
    {
      history->push_back(arms);
    }
    pending.emplace_back(id, cost(id, arms));
  }
  return arms;
}
}

int main()
{
  const std::vector<bool> both = { true, true };
  {
    // Knob 0 on saves 30 %; knob 1 on costs 20 %: the governor ends with 0 on, 1 off, and the
    // camera moving (a cost that drifts with the frame) does not confuse it.
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("saves", false);
    g->AddKnob("costs", false);
    g->SetExploitationFrames(150);
    long long id = 0;
    auto cost = [](long long f, const std::vector<bool>& a) {
      const double view = 10.0 + 3.0 * std::sin(0.05 * f); // the camera turns
      return view * (a[0] ? 0.7 : 1.0) * (a[1] ? 1.2 : 1.0);
    };
    std::vector<std::vector<bool>> history;
    const std::vector<bool> arms = Run(g, id, 60, both, cost, 2, &history);
    Check(arms[0] && !arms[1], "keeps the knob that saves, drops the one that costs");
    Check(g->GetMeasuredGain(0) < 0.0 && g->GetMeasuredGain(1) > 0.0,
      "measured gains have the right signs (" + std::to_string(g->GetMeasuredGain(0)) + ", " +
        std::to_string(g->GetMeasuredGain(1)) + ")");
    Check(!history[0][0] && !history[1][0] && !history[2][0], "nothing explored while settling");
    int onFrames = 0;
    for (size_t f = 30; f < history.size(); ++f)
    {
      onFrames += history[f][1] ? 1 : 0;
    }
    Check(onFrames == 0, "the costly arm does not run between explorations");
    // Frames pass (the camera moves on): no exploration before ExploitationFrames.
    std::vector<std::vector<bool>> later;
    Run(g, id, 40, both, cost, 2, &later);
    int explored = 0;
    for (const auto& a : later)
    {
      explored += (!a[0] || a[1]) ? 1 : 0;
    }
    Check(explored == 0, "no re-exploration within ExploitationFrames of a moving camera");
    // A scene change: both knobs are measured again.
    const int before = g->GetNumberOfExplorations(0) + g->GetNumberOfExplorations(1);
    g->Invalidate();
    Run(g, id, 40, both, cost);
    Check(g->GetNumberOfExplorations(0) + g->GetNumberOfExplorations(1) >= before + 2,
      "Invalidate() makes it measure every knob again");
  }
  {
    // Exploration order: the alternative arm in ABBA pairs.
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("k", false);
    g->SetSettlingFrames(0);
    long long id = 0;
    std::vector<std::vector<bool>> h;
    Run(g, id, 6, { true }, [](long long, const std::vector<bool>& a) { return a[0] ? 5.0 : 10.0; },
      2, &h);
    std::string order;
    for (const auto& a : h)
    {
      order += a[0] ? "A" : "B";
    }
    Check(order == "ABBAAB", "ABBA order of arms (got " + order + ")");
  }
  {
    // Noise: one frame of one arm spikes (a shader compile, another process): the arms scatter
    // more than they differ, so that exploration decides nothing and is repeated; the repeat,
    // without the spike, decides (and keeps the arm: both cost the same).
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("noisy", false);
    long long id = 0;
    auto cost = [](long long f, const std::vector<bool>&) { return f == 5 ? 100.0 : 10.0; };
    Run(g, id, 12, { true }, cost);
    Check(g->GetNumberOfExplorations(0) == 0 && !g->GetChoice(0),
      "a spiky comparison is not decided on (explorations " +
        std::to_string(g->GetNumberOfExplorations(0)) + ")");
    Run(g, id, 20, { true }, cost);
    Check(g->GetNumberOfExplorations(0) == 1 && !g->GetChoice(0),
      "the repeated measurement decides and keeps the arm (explorations " +
        std::to_string(g->GetNumberOfExplorations(0)) + ")");
  }
  {
    // The alternative is cheaper by the medians (8.5 against 10 ms) but loses one of its pairs
    // (a frame disturbed by 25 %, too little to count as noise): that is not a clear win, the
    // arm stays and is measured again once settled, and the undisturbed repeat switches; a win
    // in every pair switches at once.
    for (const bool disturbed : { true, false })
    {
      vtkNew<vtkHybridStageGovernor> g;
      g->AddKnob("close", false);
      long long id = 0;
      int alternatives = 0;
      Run(g, id, 12, { true }, [&](long long, const std::vector<bool>& a) {
        if (!a[0])
        {
          return 10.0;
        }
        return ++alternatives == 2 && disturbed ? 10.5 : 8.5;
      });
      Check(g->GetNumberOfExplorations(0) == 1 && g->GetChoice(0) == !disturbed,
        disturbed ? "a median win that loses a pair does not switch"
                  : "a win in every pair switches");
      Run(g, id, 12, { true }, [&](long long, const std::vector<bool>& a) {
        return a[0] ? 8.5 : 10.0;
      });
      Check(g->GetChoice(0) && g->GetNumberOfExplorations(0) == (disturbed ? 2 : 1),
        disturbed ? "... it is measured again soon, and the undisturbed repeat switches"
                  : "... and keeps the winner (explorations " +
            std::to_string(g->GetNumberOfExplorations(0)) + ")");
    }
  }
  {
    // An arm that loses clearly is looked at less and less often.
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("bad", false);
    g->SetExploitationFrames(10);
    long long id = 0;
    Run(g, id, 150, { true }, [](long long, const std::vector<bool>& a) { return a[0] ? 20.0 : 10.0; });
    std::cout << "  a clear loser explored " << g->GetNumberOfExplorations(0) << " times in 150 frames\n";
    Check(!g->GetChoice(0) && g->GetNumberOfExplorations(0) >= 2 && g->GetNumberOfExplorations(0) <= 5,
      "explorations of a clear loser back off (" + std::to_string(g->GetNumberOfExplorations(0)) + ")");
  }
  {
    // An alternative that costs ten times the usual frame is dropped after its first frame.
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("expensive", false);
    long long id = 0;
    std::vector<std::vector<bool>> h;
    Run(g, id, 30, { true }, [](long long, const std::vector<bool>& a) { return a[0] ? 100.0 : 10.0; },
      2, &h);
    int expensive = 0;
    for (const auto& a : h)
    {
      expensive += a[0] ? 1 : 0;
    }
    Check(!g->GetChoice(0) && expensive == 1,
      "an expensive alternative costs one frame (" + std::to_string(expensive) + ")");
  }
  {
    // An alternative at 1.8 times the frame, in a new mapper (no usual frame yet: the pair's
    // frame of the chosen arm is the measure) costs one frame at the default FailFastRatio and
    // all of its ExplorationPairs frames when the ratio allows 2.
    for (const double ratio : { 1.5, 2.0 })
    {
      vtkNew<vtkHybridStageGovernor> g;
      g->AddKnob("slower", false);
      g->SetFailFastRatio(ratio);
      g->SetSettlingFrames(0); // explores from the first frame: no recent frames to compare with
      long long id = 0;
      std::vector<std::vector<bool>> h;
      Run(g, id, 30, { true }, [](long long, const std::vector<bool>& a) { return a[0] ? 18.0 : 10.0; },
        2, &h);
      int slower = 0;
      for (const auto& a : h)
      {
        slower += a[0] ? 1 : 0;
      }
      const int expected = ratio < 1.8 ? 1 : g->GetExplorationPairs();
      Check(!g->GetChoice(0) && slower == expected && g->GetMeasuredGain(0) > 0.0,
        "FailFastRatio " + std::to_string(ratio) + ": a 1.8 times slower alternative costs " +
          std::to_string(slower) + " frames (expected " + std::to_string(expected) + ")");
    }
  }
  {
    // A profile: what one governor of this machine decided, the next one starts with (no
    // exploration in its first frames); another profile learns on its own.
    auto cheaperOn = [](long long, const std::vector<bool>& a) { return a[0] ? 5.0 : 10.0; };
    vtkNew<vtkHybridStageGovernor> first;
    first->AddKnob("k", false);
    first->SetProfile("machine A");
    long long id = 0;
    Run(first, id, 30, { true }, cheaperOn);
    Check(first->GetChoice(0), "the first governor finds the cheaper arm");
    vtkNew<vtkHybridStageGovernor> second;
    second->AddKnob("k", false);
    second->SetProfile("machine A");
    id = 0;
    std::vector<std::vector<bool>> h;
    Run(second, id, 20, { true }, cheaperOn, 2, &h);
    int off = 0;
    for (const auto& a : h)
    {
      off += a[0] ? 0 : 1;
    }
    Check(second->GetChoice(0) && off == 0 && second->GetNumberOfExplorations(0) == 0,
      "a governor of the same machine starts with it (" + std::to_string(off) + " frames off)");
    vtkNew<vtkHybridStageGovernor> other;
    other->AddKnob("k", false);
    other->SetProfile("machine B");
    id = 0;
    Run(other, id, 2, { true }, cheaperOn);
    Check(!other->GetChoice(0), "another machine's governor does not");
  }
  {
    // A one-time cost in the first frame of an arm (a stage building its data): reported as it
    // is, it makes the cheaper arm lose at once (fail fast); discarded, the arm is measured again
    // and wins.
    for (bool discard : { false, true })
    {
      vtkNew<vtkHybridStageGovernor> g;
      g->AddKnob("k", false);
      long long id = 0;
      bool built = false;
      std::deque<std::pair<long long, double>> pending;
      for (int f = 0; f < 60; ++f)
      {
        ++id;
        while (!pending.empty() && pending.front().first <= id - 2)
        {
          g->Report(pending.front().first, pending.front().second);
          pending.pop_front();
        }
        const bool on = g->Decide(id, { true })[0];
        double cost = on ? 5.0 : 10.0;
        if (on && !built)
        {
          built = true;
          cost += 200.0;
          if (discard)
          {
            g->Discard(id);
          }
        }
        pending.emplace_back(id, cost);
      }
      Check(g->GetChoice(0) == discard,
        discard ? "a discarded one-time cost: the cheaper arm wins"
                : "(reported, the one-time cost makes it lose)");
    }
  }
  {
    // A discarded frame is still the latest frame: a change right after it settles for
    // SettlingFrames from there, not from the start.
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("k", false);
    long long id = 0;
    for (int f = 0; f < 5; ++f)
    {
      g->Decide(++id, { true });
    }
    g->Discard(id);
    g->Invalidate();
    bool explored = false;
    for (int f = 0; f < g->GetSettlingFrames(); ++f)
    {
      g->Decide(++id, { true });
      explored = explored || g->IsExploring(0);
    }
    Check(!explored, "no exploration while settling after a change that followed a discarded frame");
  }
  {
    // The initial arm can be changed until the knob is measured (the mapper's guess from the
    // GL renderer), not after.
    vtkNew<vtkHybridStageGovernor> g;
    const int k = g->AddKnob("k", false);
    g->SetInitialChoice(k, true);
    long long id = 0;
    Check(g->Decide(++id, { true })[0], "a changed initial arm is the first frame's");
    Run(g, id, 40, { true }, [](long long, const std::vector<bool>& a) { return a[0] ? 10.0 : 5.0; });
    g->SetInitialChoice(k, true);
    Check(!g->GetChoice(k), "after a measurement the initial arm no longer applies");
  }
  {
    // A knob that does not apply is off and not explored; costs that never arrive do not
    // decide anything.
    vtkNew<vtkHybridStageGovernor> g;
    g->AddKnob("absent", true);
    long long id = 0;
    const std::vector<bool> arms =
      Run(g, id, 20, { false }, [](long long, const std::vector<bool>&) { return 1.0; });
    Check(!arms[0] && g->GetNumberOfExplorations(0) == 0, "an ineligible knob is off, unexplored");
    vtkNew<vtkHybridStageGovernor> silent;
    silent->AddKnob("k", false);
    id = 0;
    for (int f = 0; f < 30; ++f)
    {
      silent->Decide(++id, { true }); // no Report at all (no timer queries)
    }
    Check(!silent->GetChoice(0) && std::isnan(silent->GetMeasuredGain(0)),
      "without measurements the initial arm stays");
  }
  if (Failures)
  {
    std::cout << "FAILED (" << Failures << " failures)\n";
    return 1;
  }
  std::cout << "all passed\n";
  return 0;
}
