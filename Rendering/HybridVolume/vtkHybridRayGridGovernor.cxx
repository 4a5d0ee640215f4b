#include "vtkHybridRayGridGovernor.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkHybridRayGridGovernor);

//------------------------------------------------------------------------------
vtkHybridRayGridGovernor::vtkHybridRayGridGovernor()
{
  this->SetDistanceRange(1.0, 10.0);
}

vtkHybridRayGridGovernor::~vtkHybridRayGridGovernor() = default;

//------------------------------------------------------------------------------
void vtkHybridRayGridGovernor::SetDistanceRange(double minimum, double maximum)
{
  const auto clamp = [](double d) {
    return std::isfinite(d) ? std::min(std::max(d, 1.0), 32.0) : 1.0;
  };
  minimum = clamp(minimum);
  maximum = std::max(clamp(maximum), minimum);
  std::vector<double> ladder = { minimum };
  for (double d : { 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0 })
  {
    if (d > minimum && d < maximum)
    {
      ladder.push_back(d);
    }
  }
  if (maximum > minimum)
  {
    ladder.push_back(maximum);
  }
  if (ladder != this->Ladder)
  {
    this->Ladder = ladder;
    this->Reset();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGridGovernor::Reset()
{
  this->Costs.assign(this->Ladder.size(), Measured());
  this->Pending.clear();
  this->Current = 0;
  this->Newest = -1;
}

//------------------------------------------------------------------------------
double vtkHybridRayGridGovernor::Estimate(int rung, long long frame) const
{
  const Measured& own = this->Costs[rung];
  if (own.Frame >= 0 && frame - own.Frame <= this->RecentFrames)
  {
    return own.Milliseconds;
  }
  if (this->Newest < 0)
  {
    return -1.0;
  }
  // The newest measurement, scaled by the ratio of ray counts.
  const double ratio = this->Ladder[this->Newest] / this->Ladder[rung];
  return this->Costs[this->Newest].Milliseconds * ratio * ratio;
}

//------------------------------------------------------------------------------
double vtkHybridRayGridGovernor::Choose(long long frame, double allocatedSeconds)
{
  const int rungs = static_cast<int>(this->Ladder.size());
  if (!(allocatedSeconds < 1.0))
  {
    this->Current = 0; // a still render (NaN included): the finest grid
  }
  else if (this->Newest >= 0)
  {
    const double budget = 1000.0 * std::max(allocatedSeconds, 0.0);
    int choice = rungs - 1;
    for (int r = 0; r < rungs; ++r)
    {
      const double limit = r < this->Current ? this->FinerMargin * budget : budget;
      if (this->Estimate(r, frame) <= limit)
      {
        choice = r;
        break;
      }
    }
    this->Current = choice;
  }
  this->Pending.emplace_back(frame, this->Current);
  while (this->Pending.size() > 64)
  {
    this->Pending.pop_front(); // never reported (no timer queries): forget
  }
  return this->Ladder[this->Current];
}

//------------------------------------------------------------------------------
void vtkHybridRayGridGovernor::Report(long long frame, double milliseconds)
{
  while (!this->Pending.empty() && this->Pending.front().first < frame)
  {
    this->Pending.pop_front();
  }
  if (this->Pending.empty() || this->Pending.front().first != frame ||
    !(milliseconds >= 0.0) || !std::isfinite(milliseconds))
  {
    return;
  }
  const int rung = this->Pending.front().second;
  this->Pending.pop_front();
  this->Costs[rung] = { milliseconds, frame };
  if (this->Newest < 0 || frame >= this->Costs[this->Newest].Frame)
  {
    this->Newest = rung;
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGridGovernor::Discard(long long frame)
{
  for (auto it = this->Pending.begin(); it != this->Pending.end(); ++it)
  {
    if (it->first == frame)
    {
      this->Pending.erase(it);
      return;
    }
  }
}

//------------------------------------------------------------------------------
void vtkHybridRayGridGovernor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Ladder:";
  for (double d : this->Ladder)
  {
    os << " " << d;
  }
  os << "\n" << indent << "Distance: " << this->GetDistance() << "\n";
  os << indent << "RecentFrames: " << this->RecentFrames << "\n";
  os << indent << "FinerMargin: " << this->FinerMargin << "\n";
}
