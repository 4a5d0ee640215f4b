/**
 * @class   vtkHybridStageGovernor
 * @brief   Decides, frame by frame, whether an optional stage of the hybrid frame runs, from what
 *          it measurably saved and cost in recent frames.
 *
 * Some stages only pay on some machines and scenes: hole prediction saves hole-filling work
 * but costs CPU time that a real GPU hides and a software rasterizer (sharing the CPU) does
 * not; tiling overlaps CPU and GPU work but costs a draw, an upload and, on a tile-binning
 * rasterizer, parallelism. Each such stage is a knob with two arms, on and off. The governor
 * keeps the arm that is cheaper by measurement and re-checks it now and then:
 *
 * - Exploring a knob renders 2 * ExplorationPairs frames with the arms in ABBA order (the other
 *   knobs hold still), so a steady change of the view (a turning camera) shifts both arms
 *   alike; the other arm takes over only when it is cheaper in every pair and its median
 *   beats the current arm's by Margin. An exploration whose arms scatter more than they
 *   differ is noise (another process, a shader compile) and is repeated instead of decided
 *   on; nothing is measured in the first SettlingFrames frames after a change. An alternative
 *   frame that costs more than FailFastRatio times the usual frame (recent frames of the
 *   chosen arms; for a new mapper, the chosen arm's frame of the same pair) ends its
 *   exploration at once (the alternative lost): an expensive arm costs one frame, not
 *   ExplorationPairs.
 * - Between explorations the chosen arm runs for ExploitationFrames frames (twice as many after
 *   each exploration the other arm clearly lost, up to eight times); then the next eligible
 *   knob is explored again. Camera motion does not reset anything; a scene change
 *   that can change a knob's worth (transfer function, data, viewport size, mapper settings)
 *   calls Invalidate(), which schedules a new exploration of every knob at once.
 * - A knob that does not apply to a frame (Eligible false) is off for that frame and is not
 *   explored.
 *
 * Frame costs arrive late (GPU timer queries are read frames afterwards): Report() takes the
 * frame's id, and the governor remembers which arms every recent frame used.
 */
#ifndef vtkHybridStageGovernor_h
#define vtkHybridStageGovernor_h

#include "hybridvrRenderingHybridVolumeModule.h" // for export macro
#include "vtkObject.h"

#include <deque>  // for std::deque
#include <string> // for std::string
#include <vector> // for std::vector

class HYBRIDVRRENDERINGHYBRIDVOLUME_EXPORT vtkHybridStageGovernor : public vtkObject
{
public:
  static vtkHybridStageGovernor* New();
  vtkTypeMacro(vtkHybridStageGovernor, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Add a knob; returns its index. `initial`: the arm it starts with before measurement.
  int AddKnob(const char* name, bool initial);
  /**
   * Change the arm knob `knob` starts with (when the better guess is known only later, e.g.
   * from the GL renderer); ignored once the knob was explored or taken from a profile.
   */
  void SetInitialChoice(int knob, bool initial);
  int GetNumberOfKnobs() const { return static_cast<int>(this->Knobs.size()); }

  ///@{
  /// Frames of each arm per exploration (ABBA order). Default 3.
  vtkSetClampMacro(ExplorationPairs, int, 1, 100);
  vtkGetMacro(ExplorationPairs, int);
  ///@}
  ///@{
  /// Frames between explorations of a knob. Default 60.
  vtkSetClampMacro(ExploitationFrames, int, 1, 1000000);
  vtkGetMacro(ExploitationFrames, int);
  ///@}
  ///@{
  /// Frames after a change (and at the start) before anything is measured. Default 3.
  vtkSetClampMacro(SettlingFrames, int, 0, 1000);
  vtkGetMacro(SettlingFrames, int);
  ///@}
  ///@{
  /// Relative advantage (of the medians) the other arm needs to take over. Default 0.08.
  vtkSetClampMacro(Margin, double, 0.0, 1.0);
  vtkGetMacro(Margin, double);
  ///@}
  ///@{
  /// An alternative frame this many times the usual frame (plus 1 ms) ends its exploration.
  /// Default 1.5.
  vtkSetClampMacro(FailFastRatio, double, 1.0, 100.0);
  vtkGetMacro(FailFastRatio, double);
  ///@}

  /**
   * The arms of frame `id`. `eligible[k]`: knob k applies to this frame. Returns one flag per
   * knob (on / off).
   */
  std::vector<bool> Decide(long long id, const std::vector<bool>& eligible);

  /// The measured cost of frame `id` (milliseconds).
  void Report(long long id, double milliseconds);
  /**
   * Frame `id` (decided, its cost not yet reported) carries a one-time cost that says nothing
   * about its arms (a stage's first use building its data): its cost will be ignored, and an
   * exploration it belonged to starts over after SettlingFrames frames.
   */
  void Discard(long long id);

  /// Something changed that can change what the knobs are worth: explore them all again.
  void Invalidate();

  /**
   * What governors of this process learned on the same machine (`profile`, e.g. the GL
   * renderer): a governor that starts with a profile takes the arms other governors of that
   * profile last decided on (re-checking them after ExploitationFrames like any decision), so
   * a new mapper does not spend its first frames measuring what is known. Its own decisions
   * are added to the profile. "" (the default): no profile.
   */
  void SetProfile(const std::string& profile);
  const std::string& GetProfile() const { return this->Profile; }

  ///@{
  /// For the statistics of a frame.
  bool IsExploring(int knob) const;
  /// Median cost with the knob on minus off at its last exploration (ms; NaN: not measured).
  double GetMeasuredGain(int knob) const;
  const std::string& GetKnobName(int knob) const { return this->Knobs[knob].Name; }
  bool GetChoice(int knob) const { return this->Knobs[knob].Choice; }
  int GetNumberOfExplorations(int knob) const { return this->Knobs[knob].Explorations; }
  ///@}

protected:
  vtkHybridStageGovernor();
  ~vtkHybridStageGovernor() override;

  struct Knob
  {
    std::string Name;
    bool Choice = true;
    bool NeedsExploration = true;
    long long ExploitUntil = 0;
    int Explorations = 0;
    double Gain = 0.0; // median(on) - median(off) of the last exploration
    bool HasGain = false;
    int Backoff = 1; // ExploitationFrames times this between explorations
  };
  struct FrameRecord
  {
    long long Id = -1;
    int Explored = -1; // knob being explored, -1: none
    bool Arm = false;  // that knob's arm in this frame
    long long Exploration = -1; // which exploration (ExplorationSerial) it belonged to
    bool Discarded = false;     // Discard()ed: its cost is ignored
  };
  void FinishExploration();
  long long LatestFrame() const; // the id of the latest decided frame (0 before any)
  // This exploration decided nothing: explore the knob again SettlingFrames after the latest.
  void ExploreAgainLater(Knob& k);
  void Learn(const Knob& k);

  std::vector<Knob> Knobs;
  std::deque<FrameRecord> Recent;
  int Exploring = -1;          // knob under exploration
  int ExplorationStep = 0;     // frames of it issued
  long long ExplorationSerial = 0; // counts explorations (late costs of an ended one are ignored)
  std::vector<double> Costs[2]; // measured costs of its off / on frames
  std::deque<double> Baseline;  // costs of recent frames of the chosen arms
  bool FailedFast = false;      // the alternative of this exploration cost FailFastRatio x usual
  double FailedFastGain = 0.0;
  int NextKnob = 0;
  std::string Profile;
  bool ProfileApplied = false;
  int ExplorationPairs = 3;
  int SettlingFrames = 3;
  long long QuietUntil = -1; // first frame that may be measured (-1: from the first Decide)
  int ExploitationFrames = 60;
  double Margin = 0.08;
  double FailFastRatio = 1.5;

private:
  vtkHybridStageGovernor(const vtkHybridStageGovernor&) = delete;
  void operator=(const vtkHybridStageGovernor&) = delete;
};

#endif
