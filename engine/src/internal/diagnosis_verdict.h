// The verdict from the fault families of one or more candidate analyses (diagnosis.h), and the
// summary line that states it; docs/DIAGNOSIS.md, "Status and verdict".
#pragma once

#include <string>
#include <vector>

#include "srblab/engine/diagnosis.h"

namespace srblab::engine::internal {

struct Judgement {
  Verdict verdict = Verdict::kHealthy;
  size_t decided = 0;               // the candidate whose families the verdict rests on
  std::vector<FaultType> suspects;  // inconclusive: the parts in question, strongest first
  // Why inconclusive: the two competing families (first: the strongest), or the FTF lines and the
  // family behind them; empty otherwise.
  std::string reason;
};

// The verdict over the candidates' families (each already corrected for the candidates tried):
// the clear family of largest score names the part, unless another part's family competes
// (kCompetingScoreRatio) or, for a cage, a rolling element or race family reaches
// kSupportingScore behind its FTF lines: then inconclusive, naming the suspects. Without a clear
// family: inconclusive on a weak one, or an untestable race or rolling element family of the
// first candidate; else healthy.
Judgement Judge(const std::vector<const std::vector<FaultFamily>*>& candidates);

// d.verdict, d.suspects and d.summary from j and d's own families and band; frequencies in
// `unit` ("Hz" or "orders"); `tried`: the candidates tried (named in the summary when > 1).
void Summarize(const Judgement& j, Diagnosis& d, const std::string& unit, size_t tried);

}  // namespace srblab::engine::internal
