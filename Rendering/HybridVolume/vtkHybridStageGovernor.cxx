#include "vtkHybridStageGovernor.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

vtkStandardNewMacro(vtkHybridStageGovernor);

vtkHybridStageGovernor::vtkHybridStageGovernor() = default;
vtkHybridStageGovernor::~vtkHybridStageGovernor() = default;

namespace
{
// The arms governors of this process decided on, per profile and knob name.
std::mutex LearnedMutex;
std::map<std::string, std::map<std::string, bool>>& Learned()
{
  static std::map<std::string, std::map<std::string, bool>> learned;
  return learned;
}

double Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ABBA order over pairs: the alternative arm first in every other pair (AB BA AB ...).
bool AlternativeFirst(int pair)
{
  return pair % 2 == 0;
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
void vtkHybridStageGovernor::SetInitialChoice(int knob, bool initial)
{
  if (knob < 0 || knob >= this->GetNumberOfKnobs() || this->ProfileApplied)
  {
    return;
  }
  Knob& k = this->Knobs[knob];
  if (k.Explorations == 0 && k.NeedsExploration)
  {
    k.Choice = initial;
  }
}

//------------------------------------------------------------------------------
std::vector<bool> vtkHybridStageGovernor::Decide(long long id, const std::vector<bool>& eligible)
{
  const int n = this->GetNumberOfKnobs();
  if (this->QuietUntil < 0)
  {
    this->QuietUntil = id + this->SettlingFrames; // the first frames compile and upload
  }
  if (!this->ProfileApplied && !this->Profile.empty())
  {
    // Start from what this machine's other governors decided.
    std::lock_guard<std::mutex> lock(LearnedMutex);
    const auto found = Learned().find(this->Profile);
    for (Knob& k : this->Knobs)
    {
      if (found == Learned().end())
      {
        break;
      }
      const auto arm = found->second.find(k.Name);
      if (arm != found->second.end())
      {
        k.Choice = arm->second;
        k.NeedsExploration = false;
        k.ExploitUntil = this->QuietUntil + this->ExploitationFrames;
      }
    }
    this->ProfileApplied = true;
  }
  auto canExplore = [&](int k) { return k < static_cast<int>(eligible.size()) && eligible[k]; };
  if (this->Exploring >= 0 && !canExplore(this->Exploring))
  {
    this->Exploring = -1; // the scene no longer has that stage: drop this exploration
  }
  if (this->Exploring >= 0 && this->FailedFast)
  {
    Knob& k = this->Knobs[this->Exploring];
    ++k.Explorations;
    k.Gain = this->FailedFastGain;
    k.HasGain = true;
    k.NeedsExploration = false;
    k.Backoff = std::min(8, 2 * k.Backoff);
    k.ExploitUntil = id + static_cast<long long>(this->ExploitationFrames) * k.Backoff;
    this->Learn(k);
    this->Exploring = -1;
  }
  this->FailedFast = false;
  // Finish an exploration whose frames have all been issued once every cost is in; when some
  // never arrive (no timer, a lost query), drop it and try again later.
  if (this->Exploring >= 0 && this->ExplorationStep >= 2 * this->ExplorationPairs)
  {
    const size_t pairs = static_cast<size_t>(this->ExplorationPairs);
    if (this->Costs[0].size() >= pairs && this->Costs[1].size() >= pairs)
    {
      this->FinishExploration();
    }
    else if (this->ExplorationStep >= 2 * this->ExplorationPairs + 8)
    {
      Knob& k = this->Knobs[this->Exploring];
      k.ExploitUntil = id + this->ExploitationFrames;
      this->Exploring = -1;
    }
  }
  // No exploration while the first frames after a change still compile shaders and upload.
  if (this->Exploring < 0 && id >= this->QuietUntil)
  {
    for (int i = 0; i < n && this->Exploring < 0; ++i)
    {
      const int k = (this->NextKnob + i) % n;
      if (canExplore(k) && (this->Knobs[k].NeedsExploration || id >= this->Knobs[k].ExploitUntil))
      {
        this->Exploring = k;
        this->ExplorationStep = 0;
        ++this->ExplorationSerial;
        this->Costs[0].clear();
        this->Costs[1].clear();
        this->FailedFast = false;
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
    record.Exploration = this->ExplorationSerial;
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
    if (r.Id != id || r.Discarded)
    {
      continue;
    }
    if (r.Explored < 0)
    {
      // A frame of the chosen arms: the baseline an expensive alternative is judged against.
      this->Baseline.push_back(milliseconds);
      if (this->Baseline.size() > 8)
      {
        this->Baseline.pop_front();
      }
    }
    else if (r.Explored == this->Exploring && r.Exploration == this->ExplorationSerial)
    {
      this->Costs[r.Arm ? 1 : 0].push_back(milliseconds);
      // Fail fast: an alternative that costs FailFastRatio times the usual frame has lost; no
      // need to render its other frames. The usual frame: recent frames of the chosen arms or,
      // before there are enough of them (a new mapper), the chosen arm's frames of this
      // exploration, pair by pair.
      const Knob& k = this->Knobs[r.Explored];
      const std::vector<double>& alternative = this->Costs[k.Choice ? 0 : 1];
      const std::vector<double>& chosen = this->Costs[k.Choice ? 1 : 0];
      double worstRatio = 0.0;
      double loss = 0.0;
      auto consider = [&](double alt, double usual) {
        if (alt > this->FailFastRatio * usual + 1.0 && alt / usual > worstRatio)
        {
          worstRatio = alt / usual;
          loss = alt - usual;
        }
      };
      if (this->Baseline.size() >= 3)
      {
        if (r.Arm != k.Choice)
        {
          consider(milliseconds, Median({ this->Baseline.begin(), this->Baseline.end() }));
        }
      }
      else
      {
        for (size_t p = 0; p < std::min(alternative.size(), chosen.size()); ++p)
        {
          consider(alternative[p], chosen[p]);
        }
      }
      if (worstRatio > 0.0)
      {
        this->FailedFast = true;
        this->FailedFastGain = (k.Choice ? -1.0 : 1.0) * loss;
      }
    }
    return;
  }
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::Discard(long long id)
{
  for (FrameRecord& r : this->Recent)
  {
    if (r.Id != id)
    {
      continue;
    }
    if (r.Explored >= 0 && r.Explored == this->Exploring &&
      r.Exploration == this->ExplorationSerial)
    {
      // The exploration's frames are no longer alike: measure again, later.
      this->Knobs[r.Explored].NeedsExploration = true;
      this->Exploring = -1;
      this->QuietUntil = std::max(this->QuietUntil, this->LatestFrame() + 1 + this->SettlingFrames);
    }
    r.Discarded = true; // its cost, when it comes, is nobody's
    return;
  }
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::FinishExploration()
{
  Knob& k = this->Knobs[this->Exploring];
  k.NeedsExploration = false;
  if (!this->Costs[0].empty() && !this->Costs[1].empty())
  {
    const double off = Median(this->Costs[0]);
    const double on = Median(this->Costs[1]);
    // A spread within an arm larger than the difference between the arms is noise (another
    // process, a shader compile): measure again soon rather than decide on it.
    auto spread = [](const std::vector<double>& v) {
      return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
    };
    const double noise = std::max(spread(this->Costs[0]), spread(this->Costs[1]));
    if (noise > 2.0 * std::fabs(on - off) && noise > 0.5 * std::min(on, off))
    {
      this->ExploreAgainLater(k);
      return;
    }
    ++k.Explorations;
    k.Gain = on - off;
    k.HasGain = true;
    const double current = k.Choice ? on : off;
    const double other = k.Choice ? off : on;
    // Within a pair both arms saw nearly the same view and load: the other arm must win every
    // pair, not only the medians, so that one disturbed frame cannot flip a decision.
    const std::vector<double>& currentCosts = this->Costs[k.Choice ? 1 : 0];
    const std::vector<double>& otherCosts = this->Costs[k.Choice ? 0 : 1];
    const size_t pairs = std::min(currentCosts.size(), otherCosts.size());
    bool winsEveryPair = pairs > 0;
    for (size_t p = 0; p < pairs; ++p)
    {
      winsEveryPair = winsEveryPair && otherCosts[p] < currentCosts[p];
    }
    if (winsEveryPair && other < current * (1.0 - this->Margin))
    {
      k.Choice = !k.Choice;
      k.Backoff = 1;
    }
    else if (other < current * (1.0 - this->Margin))
    {
      // The other arm wins by the medians but loses a pair: one disturbed frame, either way.
      // Not a decision (nothing learned), and not one to keep for ExploitationFrames: measure
      // again once settled (on the frog, span trimming saved 3.7 ms a frame by the medians, lost
      // one pair, and a new mapper kept it off for 150 frames at 20 % more a frame).
      this->ExploreAgainLater(k);
      return;
    }
    else if (other > current * 1.25)
    {
      // A clear loss for the other arm: look again less often (up to 8 times the period).
      k.Backoff = std::min(8, 2 * k.Backoff);
    }
    this->Learn(k);
  }
  else
  {
    k.NeedsExploration = true; // no measurements (no timer): try again later
  }
  // The exploration counts as recent use of the knob's arm: exploit for a while.
  k.ExploitUntil =
    this->LatestFrame() + static_cast<long long>(this->ExploitationFrames) * k.Backoff;
  k.NeedsExploration = false; // without measurements: retry after ExploitationFrames
  this->Exploring = -1;
}

//------------------------------------------------------------------------------
long long vtkHybridStageGovernor::LatestFrame() const
{
  return this->Recent.empty() ? 0 : this->Recent.back().Id;
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::ExploreAgainLater(Knob& k)
{
  k.NeedsExploration = true;
  this->Exploring = -1;
  this->QuietUntil = this->LatestFrame() + 1 + this->SettlingFrames;
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::SetProfile(const std::string& profile)
{
  if (profile != this->Profile)
  {
    this->Profile = profile;
    this->ProfileApplied = false;
  }
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::Learn(const Knob& k)
{
  if (this->Profile.empty())
  {
    return;
  }
  std::lock_guard<std::mutex> lock(LearnedMutex);
  Learned()[this->Profile][k.Name] = k.Choice;
}

//------------------------------------------------------------------------------
void vtkHybridStageGovernor::Invalidate()
{
  for (Knob& k : this->Knobs)
  {
    k.NeedsExploration = true;
    k.Backoff = 1;
  }
  this->QuietUntil = this->LatestFrame() + 1 + this->SettlingFrames;
  this->Exploring = -1;
  this->Baseline.clear(); // the frames of the old scene say nothing about the new one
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
  os << indent << "FailFastRatio: " << this->FailFastRatio << "\n";
  for (const Knob& k : this->Knobs)
  {
    os << indent << k.Name << ": " << (k.Choice ? "on" : "off") << ", explorations "
       << k.Explorations << ", gain " << (k.HasGain ? k.Gain : std::nan("")) << " ms\n";
  }
}
