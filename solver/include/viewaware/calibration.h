// Coordinate-frame camera calibration (§3.2, App. A.1): the seven parameters f, (a, b, c),
// t of x ~ K [R | t] X from the annotated origin, up point and three axis segments, completed
// by the focal cues below. Callers use one entry point, Calibrate(options, input, &summary).
//
// The frame alone does not fix f (DESIGN.md, "Known pitfalls"): the axis-line equations of
// A.1 leave a one-parameter family (f, R(f)). Calibrate resolves f from these cues and
// reports them as the FocalSource: vanishing points (parallel_* lines, an axis with at least
// one parallel line gives a vanishing point), circles (circle_* arcs, see below),
// silhouettes (edges of box-like component silhouettes, or CalibrationOptions::extra_lines);
// with none of them, the prior (focal_prior, else 1.2 * max(width, height)); or fixed
// (hold_focal). Extra lines are used on the axes with fewer than two parallel lines, or on
// every axis with extra_lines_all_axes.
// Extension beyond the paper: circle arcs. Points clicked along the image of a scene circle
// in a plane perpendicular to an axis (a cup's rim, a lamp's base) fit an ellipse whose shape
// depends on the camera's orientation to that plane; with R(f) from the frame, each circle
// adds two equations on f (its five conic parameters less its centre and radius up to the
// depth scale). Turned objects (cups, lamps) have no straight 3D lines to give vanishing
// points, but rims everywhere.
// Deviation from the paper: the paper initialises R by aligning a front-view box by hand; we
// use the closed form R(f) per candidate f and pick the start with the lowest cost.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/observer.h"
#include "viewaware/scene.h"

namespace viewaware {

// The cues that fixed f: a set of flags (vanishing points, circles, silhouettes), none of
// them (kPrior), or f held (kFixed, alone).
enum class FocalSource : unsigned {
  kPrior = 0,
  kVanishingPoints = 1 << 0,
  kCircles = 1 << 1,
  kSilhouettes = 1 << 2,
  kFixed = 1 << 3,
};
constexpr FocalSource operator|(FocalSource a, FocalSource b) {
  return static_cast<FocalSource>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}
// Whether `source` holds `cue` (one flag); kPrior holds only kPrior.
constexpr bool HasCue(FocalSource source, FocalSource cue) {
  return cue == FocalSource::kPrior
             ? source == FocalSource::kPrior
             : (static_cast<unsigned>(source) & static_cast<unsigned>(cue)) != 0;
}
// "prior", "fixed", or the cues joined by '+' in flag order, e.g. "vanishing_points+circles"
// (the JSON and report spelling).
std::string ToString(FocalSource source);
bool FocalSourceFromString(const std::string& name, FocalSource* source);

// The largest distortion coefficient, k1, k2, p1, p2, k3 by index, that a lens of OpenCV's
// model takes here: |k| <= 2 radial, |p| <= 0.2 tangential (the author's calibration of the
// real circle grid: k1 -0.09, k2 0.19, k3 -0.14). Beyond, the image corners fold back and the
// undistortion has no single answer; a typed 19 is a slip, not a lens.
inline double MaxDistortionCoefficient(int i) { return i == 2 || i == 3 ? 0.2 : 2.0; }

struct CalibrationOptions {
  double focal_prior = 0.0;         // f prior (pixels); <= 0: 1.2 * max(width, height)
  double focal_prior_weight = 0.1;  // residual = weight * (f - prior) / prior (pixel-equivalent)
  // The prior as a MAP term, and the cues weighted by their noise: after a first solve, the
  // noise of the annotation's clicks (sigma) and of the extra lines is estimated by
  // variance-component estimation (CalibrationResiduals::*_noise_px), the prior weight raised
  // to sigma / focal_prior_sigma (a prior of relative standard deviation focal_prior_sigma
  // on f, in the same pixel units as the data) and the extra lines weighted by the ratio of
  // the two noise levels; then solved again, noise_rounds times, each from the last
  // solution. Exact data (sigma ~ 0) keep the weak weight; noisy data whose cues barely fix f
  // are held near the prior instead of drifting (e.g. to 4 f along a flat valley). <= 0:
  // off (one plain solve, the weights as given).
  double focal_prior_sigma = 0.3;
  int noise_rounds = 2;  // estimate -> reweighted solve rounds (with focal_prior_sigma > 0)
  bool hold_focal = false;          // keep f = focal_prior fixed (needs focal_prior > 0)
  double axis_weight = 1.0;         // weight of the axis-direction residuals (pixels)
  double line_weight = 1.0;         // weight of parallel / extra line residuals (pixels)
  double circle_weight = 1.0;       // weight of circle point residuals (pixels)
  double min_circle_width_px = 3.0; // circle arcs thinner than this (edge-on) are ignored
  // Extra lines per axis (x, y, z), images of scene lines parallel to it, from another
  // source than the annotation (silhouette edges: FocalSource::kSilhouettes); used on the
  // axes with fewer than two parallel lines, or on every axis with extra_lines_all_axes.
  // Calibrate fills them from the input's silhouettes when use_silhouettes is set.
  std::array<std::vector<Segment2d>, 3> extra_lines;
  double extra_line_weight = 1.0;  // extra lines' weight relative to line_weight
  double min_segment_length_px = 2.0;  // shorter axis / line segments are an error (pixels)
  double min_axis_angle_deg = 2.0;     // axis images closer than this in angle: error (degrees)
  double up_off_axis_warning = 0.05;   // warn when up is this far off the z line (/ |up - o|)
  int max_iterations = 100;            // Levenberg-Marquardt iterations per start
  int max_starts = 2;                  // starts refined (closed-form candidates, lowest cost)
  // When set: the solve starts from this camera alone instead of the closed-form scan (the
  // noise-reweighting rounds start from the previous solution). Falls back to the scan when
  // the camera does not evaluate.
  std::optional<Camera> start_camera;
  // Silhouette lines (CalibrationInput::silhouettes): edges of box-like component
  // silhouettes, grouped by the current camera's vanishing points.
  bool use_silhouettes = true;
  // Extra (silhouette) lines on every axis, not only on those with fewer than two parallel
  // lines. On by default since they are weighted by their own noise estimate: measured on
  // the demo at 1.5 px, the focal median went from 5.8 to 4.6 % (exact data stay at 0.00 %).
  bool extra_lines_all_axes = true;
  // f's uncertainty (CalibrationSummary::focal_sigma): focal_determined is false when
  // sigma_f / f (in log f) exceeds this. Measured on the demo at 1.5 px noise: 19 of 132
  // images above 0.2, their median focal error 13.5 % against 4.2 % for the rest.
  // <= 0: no bound.
  double max_focal_relative_sigma = 0.2;
  // The lens's distortion (OpenCV's model and order k1, k2, p1, p2, k3, in coordinates
  // normalised by the calibrated f, principal point at the image centre; all zero: none).
  // The annotation (frame, lines, circles, silhouettes) is undistorted before App. A.1; as
  // the normalisation needs f, calibration and undistortion alternate until f settles
  // (distortion_rounds at most, from the plain calibration of the raw annotation). The
  // summary's camera carries the coefficients, so that it projects through the distortion.
  // Each within +-MaxDistortionCoefficient(i) (IsValid).
  std::array<double, 5> distortion{};
  int distortion_rounds = 6;
  double silhouette_min_edge_px = 30.0;   // shorter hexagon edges are not used
  double silhouette_max_fit_px = 1.0;     // outline points this close to an edge support it
  double silhouette_min_coverage = 0.85;  // fraction of the edge supported by the outline
  double silhouette_box_like = 0.85;      // area(silhouette) / area(hexagon) at least this
  int silhouette_rounds = 3;              // group -> calibrate rounds after the first camera
  std::string source;                  // the annotation's path: trace header, error messages
  std::vector<SolverObserver*> observers;  // non-owning; see the final solve only
  // Polled at every iteration of every solve Calibrate runs (the quiet starts and rounds no
  // observer sees included) and before each: once it returns true, the calibration ends at
  // once with kUserStop (the workbench's Cancel, the CLI's Ctrl-C). An observer's kStop ends
  // it the same way (no fallback solve after it). Empty: never stops.
  std::function<bool()> stop_requested;

  // False with the reason (naming the option) for a value out of its range.
  bool IsValid(std::string* why) const;
};

// Residuals at the solution. The a1_* values are the seven equations of App. A.1 in their
// printed form, with l = (l1, l2, 1) the homogeneous line through each axis segment.
struct CalibrationResiduals {
  std::array<double, 7> a1_equations{};  // raw values (0 at an exact solution)
  std::array<double, 7> a1_relative{};   // each divided by the sum of |its terms|
  double origin_px = 0.0;                // |projected origin - annotated origin|
  double up_px = 0.0;                    // |projected up - annotated up|
  std::array<double, 3> axis_px{};       // per axis: end points' distance from the projected line
  std::array<double, 3> line_rms_px{};   // per axis: RMS end-point distance of parallel / extra lines
  std::array<double, 3> circle_rms_px{}; // per axis: RMS distance of circle points from their ellipse
  double rms_px = 0.0;                   // RMS over every pixel residual
  int count = 0;                         // the number of pixel residuals in rms_px
  // Noise estimates (pixels, one standard deviation; variance-component estimation): of the
  // annotation's clicks (frame, parallel lines, circles) and of the extra lines (0: none).
  double annotation_noise_px = 0.0;
  double extra_noise_px = 0.0;
};

// A circle arc's fitted circle, in the frame of CirclePointCost (calibration_costs.h): on the
// plane w = 1 of the camera-centred, world-aligned axes (w the circle's axis, (u, v) the next
// two in cyclic order), centre (centre_u, centre_v) and radius. ImagedCircle draws it.
struct FittedCircle {
  int axis = 2;
  double centre_u = 0.0, centre_v = 0.0, radius = 0.0;
  double rms_px = 0.0;  // RMS distance of the arc's points from the imaged circle
};

// `samples` pixels around the image of `circle` under `camera` (the ellipse the arc's points
// were fitted to).
std::vector<Eigen::Vector2d> ImagedCircle(const Camera& camera, const FittedCircle& circle,
                                          int samples = 64);

struct CalibrationSummary {
  Camera camera;
  FocalSource focal_source = FocalSource::kPrior;
  // f fixed by data or the user; false: only the default prior, a degenerate configuration,
  // or a 68 % interval wider than CalibrationOptions::max_focal_relative_sigma allows.
  bool focal_determined = false;
  // f's uncertainty from the Jacobian at the solution (pixels): the posterior covariance
  // sigma^2 (J^T J)^-1 of the weighted residuals (the focal prior's row included: it is the
  // MAP term of the solve), sigma the annotation's noise estimate
  // (CalibrationResiduals::annotation_noise_px), in log f; focal_sigma = f * sigma_log_f and
  // the 68 % interval f * exp(-+sigma_log_f) (positive, asymmetric as the valley is). It
  // covers the noise of the clicks only: a lens's distortion (CalibrationOptions::distortion)
  // or a wrong focal cue is not in it. Held f: 0 and [f, f]. Only the prior (kPrior): the
  // prior's own width, focal_prior_sigma (0.3 when that is off).
  double focal_sigma = 0.0;
  std::array<double, 2> focal_interval_68{};
  bool distortion_corrected = false;  // the annotation was undistorted (options.distortion)
  double min_singular_value = 0.0;           // of the residual Jacobian, focal prior included
  double min_singular_value_no_prior = 0.0;  // the same without the focal prior residual
  CalibrationResiduals residuals;
  std::vector<FittedCircle> circles;  // one per usable circle arc: x arcs, then y, then z
  SolveSummary solve;             // the final Levenberg-Marquardt solve
  std::vector<std::string> warnings;

  // A few lines: f with its interval and source, camera, residuals, solve, warnings.
  std::string BriefReport() const;
};

// What calibration reads: the annotated frame on a width x height image, and the outlines
// of the object's components (box-like ones give silhouette edges; may be empty).
struct CalibrationInput {
  CoordinateFrame frame;
  std::vector<Polygon2d> silhouettes;
  int width = 0, height = 0;
};
// The object's frame, its components' silhouettes and its image size.
CalibrationInput CalibrationInputOf(const ImageObject& object);

// The annotated frame (origin, up, axes, parallel lines, circles) with every point through
// camera.Undistort: what App. A.1 sees when the lens's distortion is known. Both the
// calibration and the workbench's focal valley use it.
CoordinateFrame UndistortedFrame(const CoordinateFrame& frame, const Camera& camera);

// The one calibration entry point (`viewaware calibrate`, `viewaware fit`, the workbench, the
// evaluation). Bad options: returns false with termination kFailure and the reason in
// summary->solve.message ("CalibrationOptions: ..."). Bad input throws InputError (file =
// options.source, field = the shape, e.g. "axis_z"): non-finite or zero-length shapes,
// nearly parallel axis images, a left-handed frame, up on the origin or behind it. Returns false when the solve
// fails or the result is unusable (e.g. the object behind the camera); summary->solve.message
// says why. Never returns non-finite numbers.
//
// The steps: with silhouettes (use_silhouettes, not hold_focal, an axis that takes extra
// lines), quiet rounds (no observers, no noise reweighting) find the edges: calibrate
// without them, group the box-like silhouettes' edges by that camera's vanishing points (an
// axis needs two edges or more: with its axis segment, one line more than its vanishing
// point needs), calibrate with them as extra_lines, and accept the round only when f is
// determined, within [0.25, 4] * max(width, height), and the lines fit (RMS <= 2 *
// silhouette_max_fit_px); regroup with a tighter tolerance, for silhouette_rounds rounds.
// Then the full solve (observers, noise reweighting) with the accepted edges, or without any
// when none qualified, starting from the last quiet camera; summary->warnings says how many
// edges were used.
//
// A stop (options.stop_requested, or an observer's kStop) ends every step at once: returns
// false with termination kUserStop and the message "stopped on request ..."; the summary's
// camera is then the interrupted solve's (finite, not a result) and its residuals are not
// computed.
bool Calibrate(const CalibrationOptions& options, const CalibrationInput& input,
               CalibrationSummary* summary);

// The checks Calibrate makes of the annotated frame before it solves, alone: the same
// InputError (file = options.source, field = the shape: "axis_x", "up", "parallel_y[2]") for
// a degenerate frame, a left-handed one (seen from above, +y must be counter-clockwise from
// +x: the message says to flip axis_x), up off +z; `warnings` (may be null) gets the rest.
// For the workbench's annotate stage, which shows a problem at its shape as the annotation
// grows.
void CheckCoordinateFrame(const CalibrationOptions& options, const CoordinateFrame& frame,
                          int width, int height, std::vector<std::string>* warnings);

// The focal valley: for each f, the best residual with f held (closed-form R and t, then a
// short refine). Flat in frame_cost when the frame alone leaves f free.
struct FocalValleyPoint {
  double focal = 0.0;       // pixels
  double frame_cost = 0.0;  // origin + up + axis residuals, 0.5 * sum of squares (pixels^2)
  double line_cost = 0.0;   // parallel / extra line and circle residuals, same convention
  bool valid = false;       // false: no rotation with the object in front at this f
};
std::vector<FocalValleyPoint> FocalValley(const CalibrationOptions& options,
                                          const CoordinateFrame& frame, int width, int height,
                                          const std::vector<double>& focals);

// The seven A.1 equations (printed form) for a camera and a frame; see CalibrationResiduals.
// For a camera other than the solution (the workbench evaluates them while scrubbing).
void EvaluateA1Equations(const Camera& camera, const CoordinateFrame& frame,
                         std::array<double, 7>* equations, std::array<double, 7>* relative);

}  // namespace viewaware
