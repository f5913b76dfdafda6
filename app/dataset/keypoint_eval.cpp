#include "app/dataset/keypoint_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace sm7::app {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // numpy's np.spacing(1)
constexpr int kMaxDets = 20;
constexpr int kThresholds = 10, kRecallPoints = 101;
const std::array<std::array<double, 2>, 3> kAreaRanges{
    {{0.0, 1e5 * 1e5},
     {32.0 * 32.0, 96.0 * 96.0},
     {96.0 * 96.0, 1e5 * 1e5}}};  // all, medium, large

// np.linspace(.5, .95, 10) and np.linspace(0, 1, 101): start + i * step, the last one the stop.
double oks_threshold(int t) {
  return t == kThresholds - 1 ? 0.95 : 0.5 + t * ((0.95 - 0.5) / (kThresholds - 1));
}
double recall_threshold(int r) {
  return r == kRecallPoints - 1 ? 1.0 : r * (1.0 / (kRecallPoints - 1));
}

double dt_area(const KeypointDt& d, bool use_box) {
  if (use_box) return (*d.bbox)[2] * (*d.bbox)[3];
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t k = 0; k + 2 < d.keypoints.size(); k += 3) {
    x0 = std::min(x0, d.keypoints[k]), x1 = std::max(x1, d.keypoints[k]);
    y0 = std::min(y0, d.keypoints[k + 1]), y1 = std::max(y1, d.keypoints[k + 1]);
  }
  return (x1 - x0) * (y1 - y0);
}

// A stable sort's order of `n` items by descending key.
std::vector<std::size_t> by_descending(const std::vector<double>& key) {
  std::vector<std::size_t> order(key.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] > key[b]; });
  return order;
}

struct ImageEval {
  std::vector<double> scores;                                   // the image's dts, best first
  std::vector<std::array<bool, kThresholds>> matched, ignored;  // per dt
  int gts_not_ignored = 0;
};

}  // namespace

double keypoint_oks(const KeypointGt& gt, const std::vector<double>& d,
                    const std::vector<double>& sigmas) {
  const std::size_t k = sigmas.size();
  int labelled = 0;
  for (std::size_t i = 0; i < k; ++i) labelled += gt.keypoints[3 * i + 2] > 0 ? 1 : 0;
  const double x0 = gt.bbox[0] - gt.bbox[2], x1 = gt.bbox[0] + gt.bbox[2] * 2;
  const double y0 = gt.bbox[1] - gt.bbox[3], y1 = gt.bbox[1] + gt.bbox[3] * 2;
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double xd = d[3 * i], yd = d[3 * i + 1];
    double dx, dy;
    if (labelled > 0) {
      if (!(gt.keypoints[3 * i + 2] > 0)) continue;
      dx = xd - gt.keypoints[3 * i], dy = yd - gt.keypoints[3 * i + 1];
    } else {
      dx = std::max(0.0, x0 - xd) + std::max(0.0, xd - x1);
      dy = std::max(0.0, y0 - yd) + std::max(0.0, yd - y1);
    }
    const double var = (2 * sigmas[i]) * (2 * sigmas[i]);
    sum += std::exp(-((dx * dx + dy * dy) / var / (gt.area + kEps) / 2));
    ++count;
  }
  return sum / count;
}

KeypointStats evaluate_keypoints(const std::vector<KeypointGt>& gts,
                                 const std::vector<KeypointDt>& dts, std::vector<long> image_ids,
                                 const std::vector<double>& sigmas) {
  std::sort(image_ids.begin(), image_ids.end());
  image_ids.erase(std::unique(image_ids.begin(), image_ids.end()), image_ids.end());
  std::map<long, std::vector<const KeypointGt*>> gt_of;
  std::map<long, std::vector<const KeypointDt*>> dt_of;
  for (const auto& g : gts) gt_of[g.image_id].push_back(&g);
  for (const auto& d : dts) dt_of[d.image_id].push_back(&d);
  const bool use_box = !dts.empty() && dts.front().bbox.has_value();

  // precision[t][r] and recall[t] per area range; -1 where nothing is evaluated.
  std::array<std::array<std::array<double, kRecallPoints>, kThresholds>, 3> precision;
  std::array<std::array<double, kThresholds>, 3> recall;
  for (auto& a : precision)
    for (auto& t : a) t.fill(-1.0);
  for (auto& a : recall) a.fill(-1.0);

  for (std::size_t a = 0; a < kAreaRanges.size(); ++a) {
    const auto [lo, hi] = kAreaRanges[a];
    std::vector<ImageEval> evals;
    for (long image : image_ids) {
      std::vector<const KeypointGt*> gt = gt_of[image];
      std::vector<const KeypointDt*> dt = dt_of[image];
      if (gt.empty() && dt.empty()) continue;
      // computeOks: dts by score, at most maxDets, against the gts in their own order.
      std::vector<double> score;
      for (const auto* d : dt) score.push_back(d->score);
      std::vector<const KeypointDt*> sorted;
      for (std::size_t i : by_descending(score)) sorted.push_back(dt[i]);
      if (sorted.size() > static_cast<std::size_t>(kMaxDets)) sorted.resize(kMaxDets);
      // evaluateImg: gts not ignored first (stable).
      std::vector<int> g_ignore;
      for (const auto* g : gt) {
        const bool ignore = g->iscrowd || g->num_keypoints == 0;
        g_ignore.push_back(ignore || g->area < lo || g->area > hi ? 1 : 0);
      }
      std::vector<std::size_t> gorder(gt.size());
      std::iota(gorder.begin(), gorder.end(), 0);
      std::stable_sort(gorder.begin(), gorder.end(),
                       [&](std::size_t x, std::size_t y) { return g_ignore[x] < g_ignore[y]; });
      ImageEval e;
      for (int gi : g_ignore) e.gts_not_ignored += gi == 0 ? 1 : 0;
      const std::size_t D = sorted.size(), G = gt.size();
      std::vector<std::vector<double>> oks(D, std::vector<double>(G));
      for (std::size_t i = 0; i < D; ++i)
        for (std::size_t j = 0; j < G; ++j)
          oks[i][j] = keypoint_oks(*gt[gorder[j]], sorted[i]->keypoints, sigmas);
      std::vector<std::array<bool, kThresholds>> gt_matched(G);
      for (auto& m : gt_matched) m.fill(false);
      e.matched.assign(D, {});
      e.ignored.assign(D, {});
      for (std::size_t i = 0; i < D; ++i) {
        e.scores.push_back(sorted[i]->score);
        e.matched[i].fill(false);
        e.ignored[i].fill(false);
      }
      for (int t = 0; t < kThresholds && G > 0; ++t) {
        for (std::size_t i = 0; i < D; ++i) {
          double best = std::min(oks_threshold(t), 1 - 1e-10);
          int m = -1;
          for (std::size_t j = 0; j < G; ++j) {
            const bool crowd = gt[gorder[j]]->iscrowd;
            if (gt_matched[j][t] && !crowd) continue;
            if (m > -1 && g_ignore[gorder[m]] == 0 && g_ignore[gorder[j]] == 1) break;
            if (oks[i][j] < best) continue;
            best = oks[i][j];
            m = static_cast<int>(j);
          }
          if (m == -1) continue;
          e.ignored[i][t] = g_ignore[gorder[m]] == 1;
          e.matched[i][t] = true;
          gt_matched[m][t] = true;
        }
      }
      for (std::size_t i = 0; i < D; ++i) {
        const double area = dt_area(*sorted[i], use_box);
        const bool outside = area < lo || area > hi;
        for (int t = 0; t < kThresholds; ++t)
          e.ignored[i][t] = e.ignored[i][t] || (!e.matched[i][t] && outside);
      }
      evals.push_back(std::move(e));
    }
    // accumulate
    if (evals.empty()) continue;
    std::vector<double> scores;
    std::vector<std::pair<std::size_t, std::size_t>> which;  // (image eval, dt)
    int npig = 0;
    for (std::size_t k = 0; k < evals.size(); ++k) {
      npig += evals[k].gts_not_ignored;
      for (std::size_t i = 0; i < evals[k].scores.size(); ++i) {
        scores.push_back(evals[k].scores[i]);
        which.emplace_back(k, i);
      }
    }
    if (npig == 0) continue;
    const std::vector<std::size_t> order = by_descending(scores);
    for (int t = 0; t < kThresholds; ++t) {
      std::vector<double> rc, pr;
      double tp = 0, fp = 0;
      for (std::size_t n : order) {
        const auto [k, i] = which[n];
        if (evals[k].ignored[i][t]) {
          // neither a true nor a false positive; the running sums stay
        } else if (evals[k].matched[i][t]) {
          tp += 1;
        } else {
          fp += 1;
        }
        rc.push_back(tp / npig);
        pr.push_back(tp / (fp + tp + kEps));
      }
      const std::size_t nd = rc.size();
      recall[a][t] = nd ? rc.back() : 0.0;
      for (std::size_t i = nd; i-- > 1;)
        if (pr[i] > pr[i - 1]) pr[i - 1] = pr[i];
      for (int r = 0; r < kRecallPoints; ++r) {
        const std::size_t pi =
            std::lower_bound(rc.begin(), rc.end(), recall_threshold(r)) - rc.begin();
        precision[a][t][r] = pi < nd ? pr[pi] : 0.0;
      }
    }
  }

  // summarize: the mean of the entries > -1.
  const auto ap = [&](int a, int only_t) {
    double sum = 0;
    int n = 0;
    for (int t = 0; t < kThresholds; ++t) {
      if (only_t >= 0 && t != only_t) continue;
      for (double p : precision[a][t])
        if (p > -1) sum += p, ++n;
    }
    return n ? sum / n : -1.0;
  };
  const auto ar = [&](int a, int only_t) {
    double sum = 0;
    int n = 0;
    for (int t = 0; t < kThresholds; ++t) {
      if (only_t >= 0 && t != only_t) continue;
      if (recall[a][t] > -1) sum += recall[a][t], ++n;
    }
    return n ? sum / n : -1.0;
  };
  KeypointStats s;
  s.stats = {ap(0, -1), ap(0, 0), ap(0, 5), ap(1, -1), ap(2, -1),
             ar(0, -1), ar(0, 0), ar(0, 5), ar(1, -1), ar(2, -1)};
  return s;
}

}  // namespace sm7::app
