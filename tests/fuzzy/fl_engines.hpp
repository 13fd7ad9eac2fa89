#pragma once
// Two controllers built with fuzzylite's own API; their FLL, written by
// fuzzylite's FllExporter, is committed under data/ (checked by the oracle test).
#include <fl/Headers.h>

#include <memory>

namespace fzm::fuzzy::testing {

// A Mamdani engine using most term types fuzzylite and fzm share.
inline std::unique_ptr<fl::Engine> fl_mamdani() {
  auto e = std::make_unique<fl::Engine>("obstacle_mamdani");
  e->setDescription("written by fuzzylite 6");
  auto* d = new fl::InputVariable("distance", 0.0, 4.0);
  d->addTerm(new fl::Ramp("near", 1.5, 0.25));
  d->addTerm(new fl::Triangle("medium", 0.5, 1.75, 3.0));
  d->addTerm(new fl::Trapezoid("far", 2.0, 3.0, 3.5, 4.0));
  e->addInputVariable(d);
  auto* a = new fl::InputVariable("angle", -1.5, 1.5);
  a->addTerm(new fl::Sigmoid("right", -0.5, -8.0));
  a->addTerm(new fl::Gaussian("ahead", 0.0, 0.35));
  a->addTerm(new fl::Bell("left", 1.0, 0.5, 2.0));
  e->addInputVariable(a);
  auto* s = new fl::OutputVariable("turn", -1.0, 1.0);
  s->setDefuzzifier(new fl::Centroid(200));
  s->setAggregation(new fl::Maximum);
  s->setDefaultValue(0.0);
  s->addTerm(new fl::Triangle("hard_right", -1.0, -0.7, -0.3));
  s->addTerm(new fl::Triangle("right", -0.6, -0.3, 0.0));
  s->addTerm(new fl::Triangle("straight", -0.2, 0.0, 0.2));
  s->addTerm(new fl::Triangle("left", 0.0, 0.3, 0.6));
  s->addTerm(new fl::Rectangle("hard_left", 0.45, 1.0));
  e->addOutputVariable(s);
  auto* rb = new fl::RuleBlock("rules");
  rb->setConjunction(new fl::Minimum);
  rb->setImplication(new fl::AlgebraicProduct);
  rb->setActivation(new fl::General);
  for (const char* r : {"if distance is near and angle is ahead then turn is hard_left",
                        "if distance is near and angle is left then turn is hard_right",
                        "if distance is near and angle is right then turn is hard_left",
                        "if distance is medium and angle is ahead then turn is left with 0.8",
                        "if distance is medium and angle is left then turn is right",
                        "if distance is medium and angle is right then turn is left",
                        "if distance is far then turn is straight"}) {
    rb->addRule(fl::Rule::parse(r, e.get()));
  }
  e->addRuleBlock(rb);
  return e;
}

// A first-order Takagi-Sugeno engine.
inline std::unique_ptr<fl::Engine> fl_sugeno() {
  auto e = std::make_unique<fl::Engine>("speed_sugeno");
  auto* x = new fl::InputVariable("gap", 0.0, 2.0);
  x->addTerm(new fl::Ramp("small", 1.0, 0.0));
  x->addTerm(new fl::Ramp("large", 0.5, 2.0));
  e->addInputVariable(x);
  auto* g = new fl::InputVariable("goal", 0.0, 10.0);
  g->addTerm(new fl::Trapezoid("near", 0.0, 0.0, 1.0, 3.0));
  g->addTerm(new fl::Trapezoid("away", 1.0, 3.0, 10.0, 10.0));
  e->addInputVariable(g);
  auto* v = new fl::OutputVariable("speed", -1.0, 1.0);
  v->setDefuzzifier(new fl::WeightedAverage("TakagiSugeno"));
  v->setDefaultValue(fl::nan);
  v->addTerm(new fl::Constant("stop", -0.8));
  v->addTerm(new fl::Linear("slow", {0.2, 0.05, -0.1}, e.get()));
  v->addTerm(new fl::Constant("fast", 0.6));
  e->addOutputVariable(v);
  auto* rb = new fl::RuleBlock("rules");
  rb->setConjunction(new fl::AlgebraicProduct);
  rb->setActivation(new fl::General);
  for (const char* r :
       {"if gap is small then speed is stop", "if gap is large and goal is near then speed is slow",
        "if gap is large and goal is away then speed is fast"}) {
    rb->addRule(fl::Rule::parse(r, e.get()));
  }
  e->addRuleBlock(rb);
  return e;
}

}  // namespace fzm::fuzzy::testing
