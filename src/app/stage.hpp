// Studies as sequences of stages (pack a layer, insert a grid, settle, load increment k, open the
// void, shear), each with its own stop rule, progress line, output and checkpointed state. One
// run loop (StudyRun, study_run.hpp) drives every study; a study file only says which stages it
// has and what they do.
//
// A stage sees the run through StudyRun: the DEM system, the coupling if there is one, the clock
// of the stage (steps and simulated time since it began). Everything a stage keeps across steps
// that a resumed run needs goes through save()/load() as named numbers (SavedState), which a
// checkpoint stores; everything else must be derived from the engine's state.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fedem {

class StudyRun;
class CheckpointWriter;
class CheckpointReader;

enum class StageStatus { running, done, failed };

// Named numbers and series of numbers, the same on every rank (a stage's or a study's state).
struct SavedState {
  std::map<std::string, double> scalars;
  std::map<std::string, std::vector<double>> series;
  // The scalar `key`, or `fallback` if it is not there.
  double get(const std::string &key, double fallback = 0) const {
    const auto it = scalars.find(key);
    return it == scalars.end() ? fallback : it->second;
  }
  const std::vector<double> &list(const std::string &key) const {
    static const std::vector<double> none;
    const auto it = series.find(key);
    return it == series.end() ? none : it->second;
  }
  // Collective: into group `group` of a checkpoint (scalars as attributes, series as datasets
  // written by rank 0), and back (every rank reads all).
  void write(CheckpointWriter &w, const std::string &group) const;
  static SavedState read(const CheckpointReader &r, const std::string &group);
};

class Stage {
 public:
  explicit Stage(std::string label) : label_(std::move(label)) {}
  virtual ~Stage() = default;
  Stage(const Stage &) = delete;
  Stage &operator=(const Stage &) = delete;

  // "layer 3", "q = 50 kPa": progress lines, output names and measurements use it.
  const std::string &label() const { return label_; }

  // Collective. Sets the stage up (bodies, targets, particles, holds) when it starts afresh; not
  // called when a run resumes inside the stage (load() is, after the engine was restored).
  virtual void begin(StudyRun &run) {}
  // The step of the run at which the stage ends, when that is known as it starts (a fixed number
  // of steps, fixed_steps.hpp); -1: it ends by its stop rule alone. The progress line then shows
  // it and the ETA follows from it, and a stage whose last step is reached already (none asked,
  // or a run resumed from a checkpoint of that step) ends without a step.
  virtual std::int64_t last_step() const { return -1; }
  // Collective, after every DE step (and the coupling's part of it): the stop rule. Cheap on most
  // steps; collective measurements only on steps every rank agrees on (e.g. every k steps).
  virtual StageStatus after_step(StudyRun &run) = 0;
  // Collective: results of the stage (recorded, written).
  virtual void end(StudyRun &run, StageStatus status) {}
  // Why the stage failed (after after_step returned failed): one line.
  virtual std::string failure() const { return ""; }
  // Collective: the stage's own part of a progress line ("unbalanced 3e-3 (tol 1e-3), s = 2.1
  // mm"), and an estimate of the seconds left at the current speed (negative: unknown; not asked
  // of a stage with a last_step()). Called on every rank when a progress line is due.
  virtual std::string progress(StudyRun &run) { return ""; }
  virtual double eta_seconds(double steps_per_second) const { return -1; }

  virtual void save(SavedState &s) const {}
  virtual void load(const SavedState &s) {}

 private:
  std::string label_;
};

// A study: its stages, what it does between them, and its checkpoint sections.
class Study {
 public:
  virtual ~Study() = default;
  // "footing", "pack": the progress-line tag.
  virtual std::string name() const = 0;
  // Collective: stage `index` (0, 1, ...), built from the study's state as it is when the stage
  // starts (or resumes); nullptr when the study has no more stages.
  virtual std::unique_ptr<Stage> stage(int index) = 0;
  // Collective: after stage `index` ended (its end() has run). Returns false to stop the study.
  virtual bool stage_finished(StudyRun &run, int index, Stage &stage, StageStatus status) { return true; }
  // Collective: every module's checkpoint section and the study's own state; returns a short note
  // for the log line. StudyRun adds the stage position and the stage's state itself.
  virtual std::string save(CheckpointWriter &w) = 0;
};

}  // namespace fedem
