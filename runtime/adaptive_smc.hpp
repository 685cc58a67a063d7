// Adaptive-gain sliding mode control of paper 004 (Plestan et al. 2010): v = −K(t)·sign(σ) with the gain
// dynamics of Huang et al. 2008, Lee & Utkin 2007, and Plestan et al. Algorithms 1 and 2, run at the
// sample time Te (the gain and filter ODEs are stepped with explicit Euler at Te: u_k = −K_k sign σ_k,
// then K_{k+1} = K_k + Te·K̇(σ_k, K_k)). ε(t) = c_ε·K(t)·Te (c_ε = 2 in the tutorial, 4 for the
// actuator) is the band of Algorithms 1 and 2; the other laws report it too (it defines the
// reaching time |σ| ≤ ε of every law).
// The SlidingChannel turns measurements into σ and the virtual input v into the plant input:
// u = v/Γ for the tutorial, u = (−Ψ_Nom + v)/Γ_Nom for the electropneumatic actuator.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "plants/electropneumatic.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

class AdaptiveGain {
 public:
  virtual ~AdaptiveGain() = default;
  virtual std::string name() const = 0;
  virtual double gain() const = 0;  // K_k
  // Advance from sample k to k + 1 with the sliding variable σ_k and ε_k.
  virtual void update(double sigma, double epsilon, double te) = 0;
  virtual double filter_state() const { return kNaN; }  // τ of the laws that have one
};

// Huang et al. 2008: K̇ = K̄|σ|.
class HuangGain : public AdaptiveGain {
 public:
  HuangGain(double k0, double k_bar) : k_(k0), k_bar_(k_bar) {}
  std::string name() const override { return "huang"; }
  double gain() const override { return k_; }
  void update(double sigma, double epsilon, double te) override;

 private:
  double k_, k_bar_;
};

// Lee & Utkin 2007: K = K̄|τ| + K1, λ τ̇ = sign(σ) − τ.
class LeeUtkinGain : public AdaptiveGain {
 public:
  LeeUtkinGain(double k_bar, double k1, double lambda) : k_bar_(k_bar), k1_(k1), lambda_(lambda) {}
  std::string name() const override { return "lee-utkin"; }
  double gain() const override { return k_bar_ * std::abs(tau_) + k1_; }
  void update(double sigma, double epsilon, double te) override;
  double filter_state() const override { return tau_; }

 private:
  double k_bar_, k1_, lambda_, tau_ = 0.0;
};

// Plestan Algorithm 1: K̇ = K̄1|σ| while |σ| > ε; from the first sample t* with |σ| ≤ ε,
// K = K(t*)·|τ| + K̄3 with T_f τ̇ + τ = sign(σ) (running from t = 0); back to K̇ = K̄1|σ| when |σ| > ε.
class PlestanAlgorithm1Gain : public AdaptiveGain {
 public:
  PlestanAlgorithm1Gain(double k0, double k_bar1, double k_bar3, double filter_time)
      : k_(k0), k_bar1_(k_bar1), k_bar3_(k_bar3), filter_time_(filter_time) {}
  std::string name() const override { return "plestan-1"; }
  double gain() const override { return k_; }
  void update(double sigma, double epsilon, double te) override;
  double filter_state() const override { return tau_; }
  bool sliding() const { return sliding_; }

 private:
  double k_, k_bar1_, k_bar3_, filter_time_, tau_ = 0.0, k_star_ = 0.0;
  bool sliding_ = false;
};

// Plestan Algorithm 2: K̇ = K̄|σ| sign(|σ| − ε) if K > μ, K̇ = μ if K ≤ μ.
class PlestanAlgorithm2Gain : public AdaptiveGain {
 public:
  PlestanAlgorithm2Gain(double k0, double k_bar, double mu) : k_(k0), k_bar_(k_bar), mu_(mu) {}
  std::string name() const override { return "plestan-2"; }
  double gain() const override { return k_; }
  void update(double sigma, double epsilon, double te) override;

 private:
  double k_, k_bar_, mu_;
};

class SlidingChannel {
 public:
  virtual ~SlidingChannel() = default;
  virtual double sliding_variable(const StepInput& in) = 0;
  virtual double plant_input(const StepInput& in, double v) = 0;
};

// σ = y[0], u = v / Γ.
class DirectChannel : public SlidingChannel {
 public:
  explicit DirectChannel(double gamma = 1.0) : gamma_(gamma) {}
  double sliding_variable(const StepInput& in) override { return in.y[0]; }
  double plant_input(const StepInput&, double v) override { return v / gamma_; }

 private:
  double gamma_;
};

// σ = λ²e + 2λė + ë of the actuator, u = (−Ψ_Nom + v)/Γ_Nom(sign) with the nominal model.
class ElectropneumaticChannel : public SlidingChannel {
 public:
  ElectropneumaticChannel(plants::ElectropneumaticParams nominal, double lambda, double amplitude, double period)
      : nominal_(nominal), lambda_(lambda), amplitude_(amplitude), period_(period) {}
  double sliding_variable(const StepInput& in) override;
  double plant_input(const StepInput& in, double v) override;

 private:
  plants::ElectropneumaticParams nominal_;
  double lambda_, amplitude_, period_;
};

class AdaptiveSmcController : public Controller {
 public:
  AdaptiveSmcController(std::unique_ptr<AdaptiveGain> gain, std::unique_ptr<SlidingChannel> channel,
                        double epsilon_factor);
  std::string name() const override { return gain_->name(); }
  double control(const StepInput& in) override;
  std::vector<std::string> log_names() const override { return {"sigma", "K", "epsilon", "v_law", "tau"}; }
  void log_values(double* out) const override;
  bool has_sliding_variable() const override { return true; }
  double sliding_variable() const override { return sigma_; }
  double sliding_band() const override { return epsilon_; }
  double gain() const { return gain_logged_; }
  double epsilon() const { return epsilon_; }
  const AdaptiveGain& law() const { return *gain_; }

 private:
  std::unique_ptr<AdaptiveGain> gain_;
  std::unique_ptr<SlidingChannel> channel_;
  double epsilon_factor_;
  double sigma_ = 0, epsilon_ = 0, v_ = 0, gain_logged_ = 0, tau_logged_ = kNaN;
};

}  // namespace sliver::runtime
