#include "etalon/renderer/csg.h"

#include <gtest/gtest.h>

#include <random>

#include "etalon/renderer/shapes.h"

namespace etalon {
namespace {

// Table 3.2.1 of §3.2.4, cell by cell: rows (φA, φB) → φ(¬A), φ(A−B), φ(B−A), φ(A+B), φ(A&B).
struct Row {
  int a, b, notA, aMinusB, bMinusA, aPlusB, aAndB;
};
constexpr Row kTable321[] = {
    {-1, -1, 1, -1, -1, -1, -1}, {-1, 0, 1, -1, 0, 0, -1}, {-1, 1, 1, -1, 1, 1, -1},
    {0, -1, 0, 0, -1, 0, -1},    {0, 0, 0, -1, -1, 0, 0},  {0, 1, 0, -1, 0, 1, 0},
    {1, -1, -1, 1, -1, 1, -1},   {1, 0, -1, 0, -1, 1, 0},  {1, 1, -1, -1, -1, 1, 1},
};

TEST(Table321, MembershipFunctionsMatchEveryCell) {
  for (const Row& r : kTable321) {
    SCOPED_TRACE(testing::Message() << "phiA=" << r.a << " phiB=" << r.b);
    EXPECT_EQ(PhiComplement(r.a), r.notA);
    EXPECT_EQ(PhiDifference(r.a, r.b), r.aMinusB);
    EXPECT_EQ(PhiDifference(r.b, r.a), r.bMinusA);
    EXPECT_EQ(PhiUnion(r.a, r.b), r.aPlusB);
    EXPECT_EQ(PhiIntersection(r.a, r.b), r.aAndB);
  }
}

// The same table reproduced geometrically: two boxes A = [0,2]³ and B = [1,3]×[0,2]×[0,2] and points
// chosen to realise each (φA, φB) pair, classified through CSG trees.
TEST(Table321, CsgTreesReproduceTheTableAtRealPoints) {
  std::vector<Primitive> prims = {MakeBox({0, 0, 0}, {2, 2, 2}), MakeBox({1, 0, 0}, {3, 2, 2})};
  prims[0].index = 0;
  prims[1].index = 1;
  auto tree = [&](CsgOp op, std::vector<std::int32_t> order) {
    std::vector<CsgNode> nodes(3);
    nodes[0].op = CsgOp::kPrimitive;
    nodes[0].prim = 0;
    nodes[1].op = CsgOp::kPrimitive;
    nodes[1].prim = 1;
    nodes[2].op = op;
    nodes[2].children = order;
    CsgTree t(nodes, 2);
    t.Finalize(prims);
    return t;
  };
  // Points per (φA, φB): on A's face x=0 is φA=0; x=2 is on A and inside B, etc.
  struct P {
    int a, b;
    Vec3 p;
  };
  const P pts[] = {{-1, -1, {5, 1, 1}},  {-1, 0, {3, 1, 1}},  {-1, 1, {2.5, 1, 1}},
                   {0, -1, {0, 1, 1}},   {0, 0, {1.5, 2, 1}}, {0, 1, {2, 1, 1}},
                   {1, -1, {0.5, 1, 1}}, {1, 0, {1, 1, 1}},   {1, 1, {1.5, 1, 1}}};
  const CsgTree uni = tree(CsgOp::kUnion, {0, 1}), inter = tree(CsgOp::kIntersection, {0, 1});
  const CsgTree amb = tree(CsgOp::kDifference, {0, 1}), bma = tree(CsgOp::kDifference, {1, 0});
  for (const P& q : pts) {
    SCOPED_TRACE(testing::Message() << "phiA=" << q.a << " phiB=" << q.b);
    ASSERT_EQ(prims[0].Classify(q.p, 1e-9), q.a);
    ASSERT_EQ(prims[1].Classify(q.p, 1e-9), q.b);
    EXPECT_EQ(uni.Classify(prims, q.p, 1e-9), PhiUnion(q.a, q.b));
    EXPECT_EQ(inter.Classify(prims, q.p, 1e-9), PhiIntersection(q.a, q.b));
    EXPECT_EQ(amb.Classify(prims, q.p, 1e-9), PhiDifference(q.a, q.b));
    EXPECT_EQ(bma.Classify(prims, q.p, 1e-9), PhiDifference(q.b, q.a));
  }
}

// The book's worked example: O = (A − B) & C with φC = 0, φA = −1, φB = −1 gives φ(O) = −1.
TEST(Table321, BooksWorkedExample) {
  EXPECT_EQ(PhiIntersection(PhiDifference(-1, -1), 0), -1);
  // Fig. 3.2.13: O2 = (Π3 − Π1) + Π2 with φ = (−1, 1, −1) for (Π1, Π2, Π3): inside.
  EXPECT_EQ(PhiUnion(PhiDifference(-1, -1), 1), 1);
}

// Property: along random rays through random trees, span interiors classify inside and gaps outside.
TEST(CsgTree, SpansAgreeWithPointClassification) {
  const unsigned seed = 20261213;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Primitive> prims;
    for (int k = 0; k < 6; ++k) {
      const Vec3 c(u(rng), u(rng), u(rng));
      switch (k % 3) {
        case 0:
          prims.push_back(MakeBox(c - Vec3(0.5 + 0.3 * u(rng)), c + Vec3(0.4 + 0.3 * u(rng))));
          break;
        case 1:
          prims.push_back(MakeSphere(c, 0.6 + 0.3 * u(rng)));
          break;
        default:
          prims.push_back(MakeCone(c, 0.5 + 0.2 * u(rng), c + Vec3(u(rng), u(rng), 1), 0.2 * (u(rng) + 1)));
          break;
      }
      prims.back().index = k;
    }
    // ((P0 + P1) − P2) & ¬(P3 & P4) + P5, a tree with every operation.
    std::vector<CsgNode> n(12);
    for (int k = 0; k < 6; ++k) {
      n[static_cast<size_t>(k)].op = CsgOp::kPrimitive;
      n[static_cast<size_t>(k)].prim = k;
    }
    n[6].op = CsgOp::kUnion;
    n[6].children = {0, 1};
    n[7].op = CsgOp::kDifference;
    n[7].children = {6, 2};
    n[8].op = CsgOp::kIntersection;
    n[8].children = {3, 4};
    n[9].op = CsgOp::kComplement;
    n[9].children = {8};
    n[10].op = CsgOp::kIntersection;
    n[10].children = {7, 9};
    n[11].op = CsgOp::kUnion;
    n[11].children = {10, 5};
    CsgTree t(n, 11);
    t.Finalize(prims);
    for (int r = 0; r < 50; ++r) {
      const Ray ray{Vec3(u(rng), u(rng), u(rng)) * 4.0, glm::normalize(Vec3(u(rng), u(rng), u(rng)))};
      const Ray back{ray.o, ray.d};
      SpanList s;
      t.Spans(prims, back, RayInv(back), -10, 10, 1e-9, s);
      for (int i = 0; i < s.size(); ++i) {
        ASSERT_LE(s[i].in.t, s[i].out.t);
        if (i > 0) {
          ASSERT_LT(s[i - 1].out.t, s[i].in.t);
        }
        const double mid = 0.5 * (s[i].in.t + s[i].out.t);
        if (s[i].out.t - s[i].in.t > 1e-6) {
          EXPECT_EQ(t.Classify(prims, ray.At(mid), 1e-9), 1) << "trial " << trial;
        }
        if (i > 0 && s[i].in.t - s[i - 1].out.t > 1e-6) {
          EXPECT_EQ(t.Classify(prims, ray.At(0.5 * (s[i - 1].out.t + s[i].in.t)), 1e-9), -1) << "trial " << trial;
        }
      }
    }
  }
}

// Property: FirstHit (nearest-first union search) equals the first span entry of the full list.
TEST(CsgTree, FirstHitMatchesFullSpanList) {
  const unsigned seed = 77;
  SCOPED_TRACE(testing::Message() << "seed " << seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Primitive> prims;
  std::vector<CsgNode> n;
  CsgNode root;
  root.op = CsgOp::kUnion;
  for (int k = 0; k < 40; ++k) {
    const Vec3 c(u(rng) * 5, u(rng) * 5, u(rng) * 5);
    prims.push_back(k % 2 ? MakeSphere(c, 0.5) : MakeBox(c - Vec3(0.4), c + Vec3(0.4)));
    prims.back().index = k;
    CsgNode leaf;
    leaf.prim = k;
    n.push_back(leaf);
    root.children.push_back(k);
  }
  n.push_back(root);
  CsgTree t(n, 40);
  t.Finalize(prims);
  ASSERT_FALSE(t.nodes()[40].bvh.empty());
  int hits = 0;
  for (int r = 0; r < 5000; ++r) {
    const Ray ray{Vec3(u(rng), u(rng), 1) * 12.0, glm::normalize(Vec3(u(rng) * 0.5, u(rng) * 0.5, -1))};
    const RayInv ri(ray);
    SpanList s;
    t.Spans(prims, ray, ri, 0, 100, 1e-9, s);
    auto h = t.FirstHit(prims, ray, ri, 0, 100, 1e-9);
    ASSERT_EQ(h.has_value(), !s.empty());
    if (h) {
      ++hits;
      EXPECT_EQ(h->t, s[0].in.t);
      EXPECT_EQ(h->prim, s[0].in.prim);
    }
    EXPECT_EQ(t.AnyHit(prims, ray, ri, 0, 100, 1e-9), !s.empty());
  }
  EXPECT_GT(hits, 200);  // the property was exercised on real hits
}

}  // namespace
}  // namespace etalon
