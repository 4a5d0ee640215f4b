#include "vtkHybridStageGovernor.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkHybridStageGovernor);

vtkHybridStageGovernor::vtkHybridStageGovernor() = default;
vtkHybridStageGovernor::~vtkHybridStageGovernor() = default;

namespace
{
double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ABBA order over pairs: the alternative arm first in pairs 0, 3, 4, 7, 8, ...
bool AlternativeFirst(int pair)
{
  return ((pair + 1) / 2) % 2 == 0;
}
}

//------------------------------------------------------------------------------
int vtkHybridStageGovernor::AddKnob(const char* name, bool initial)
{
  Knob k;
  k.Name = name;
  k.Choice = initial;
  this->Knobs.push_back(k);
  return static_cast<int>(this->Knobs.size()) - 1;
}

//------------------------------------------------------------------------------
std::vector<bool> vtkHybridStageGovernor::Decide(long long id, const std::vector<bool>& eligible)
{
  const int n = this->GetNumberOfKnobs();
  auto canExplore = [&](int k) { return k < static_cast<int>(eligible.size()) && eligible[k]; };
  if (this->Exploring >= 0 && !canExplore(this->Exploring))
  {
    this->Exploring = -1; // the scene no longer has that stage: drop this exploration
  }
  // Finish an exploration whose frames have all been issued once their costs are in (or
  // give up on the missing ones after a few frames).
  if (this->Exploring >= 0 && this->ExplorationStep >= 2 * this->ExplorationPairs)
  {
    const size_t have = this->Costs[0].size() + this->Costs[1].size();
    const bool late = this->ExplorationStep >= 2 * this->ExplorationPairs + 4;
    if (have >= static_cast<size_t>(2 * this->ExplorationPairs) || late)
    {
      this->FinishExploration();
    }
  }
  if (this->Exploring < 0)
  {
    for (int i = 0; i < n && this->Exploring < 0; ++i)
    {
      const int k = (this->NextKnob + i) % n;
      if (canExplore(k) && (this->Knobs[k].NeedsExploration || id >= this->Knobs[k].ExploitUntil))
      {
        this->Exploring = k;
        this->ExplorationStep = 0;
        this->Costs[0].clear();
        this->Costs[1].clear();
        this->NextKnob = (k + 1) % n;
      }
    }
  }

  std::vector<bool> arms(n, false);
  FrameRecord record;
  record.Id = id;
  for (int k = 0; k < n; ++k)
  {
    arms[k] = canExplore(k) && this->Knobs[k].Choice;
  }
  if (this->Exploring >= 0 && this->ExplorationStep < 2 * this->ExplorationPairs)
  {
    const int k = this->Exploring;
    const int pair = this->ExplorationStep / 2;
    const bool firstOfPair = this->ExplorationStep % 2 == 0;
    const bool alternative = firstOfPair == AlternativeFirst(pair);
    arms[k] = alternative ? !this->Knobs[k].Choice : this->Knobs[k].Choice;
    record.Explored = k;
    record.Arm = arms[k];
  }
  if (this->Exploring >= 0)
  {
    ++this->ExplorationStep;
  }
  this->Recent.push_back(record);
  while (this->Recent.size() > 64)
  {
    this->Recent.pop_front();
  }
  return arms;
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::Report(long long id, double milliseconds)
{
  if (!(milliseconds >= 0.0) || !std::isfinite(milliseconds))
  {
    return;
  }
  for (const FrameRecord& r : this->Recent)
  {
    if (r.Id == id)
    {
      if (r.Explored >= 0 && r.Explored == this->Exploring)
      {
        this->Costs[r.Arm ? 1 : 0].push_back(milliseconds);
      }
      return;
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::FinishExploration()
{
  Knob& k = this->Knobs[this->Exploring];
  ++k.Explorations;
  k.NeedsExploration = false;
  if (!this->Costs[0].empty() && !this->Costs[1].empty())
  {
    const double off = Median(this->Costs[0]);
    const double on = Median(this->Costs[1]);
    k.Gain = on - off;
    k.HasGain = true;
    const double current = k.Choice ? on : off;
    const double other = k.Choice ? off : on;
    if (other < current * (1.0 - this->Margin))
    {
      k.Choice = !k.Choice;
    }
  }
  else
  {
    k.NeedsExploration = true; // no measurements (no timer): try again later
  }
  // The exploration counts as recent use of the knob's arm: exploit for a while.
  long long last = this->Recent.empty() ? 0 : this->Recent.back().Id;
  k.ExploitUntil = last + this->ExploitationFrames;
  if (k.NeedsExploration)
  {
    k.NeedsExploration = false; // retry after ExploitationFrames, not at once
  }
  this->Exploring = -1;
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::Invalidate()
{
  for (Knob& k : this->Knobs)
  {
    k.NeedsExploration = true;
  }
}

//------------------------------------------------------------------------------
bool vtkHybridStageGovernor::IsExploring(int knob) const
{
  return this->Exploring == knob;
}

//------------------------------------------------------------------------------
double vtkHybridStageGovernor::GetMeasuredGain(int knob) const
{
  const Knob& k = this->Knobs[knob];
  return k.HasGain ? k.Gain : std::nan("");
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ExplorationPairs: " << this->ExplorationPairs << "\n";
  os << indent << "ExploitationFrames: " << this->ExploitationFrames << "\n";
  os << indent << "Margin: " << this->Margin << "\n";
  for (const Knob& k : this->Knobs)
  {
    os << indent << k.Name << ": " << (k.Choice ? "on" : "off") << ", explorations "
       << k.Explorations << ", gain " << (k.HasGain ? k.Gain : std::nan("")) << " ms\n";
  }
}
