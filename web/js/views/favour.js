// Which move a cell favours, for the grid and the inspector alike. A favourite is a claim
// about the policy, so it is made only when it means something: a clear leader is above
// LEAD_MIN and ahead of the runner-up by LEAD_MARGIN (a visible difference in arrow length);
// moves within the margin of a leader above LEAD_MIN are a tie, and shown as one; below
// LEAD_MIN (the uniform start, a three-way split) nothing is singled out.

export const LEAD_MIN = 0.4;
export const LEAD_MARGIN = 0.1;
// Probabilities are rounded sums: 0.5 - 0.4 is 0.09999999999999998, which is the margin.
const EPS = 1e-9;

/** `{leader, tied}`: the clear leader's move (or -1) and the tied leaders' moves (or []). */
export function favoured(probs) {
  const none = { leader: -1, tied: [] };
  if (!Array.isArray(probs) || probs.length !== 4 || !probs.every(Number.isFinite)) return none;
  let top = 0;
  for (let a = 1; a < 4; a++) if (probs[a] > probs[top]) top = a;
  if (!(probs[top] > LEAD_MIN)) return none;
  let second = -Infinity;
  for (let a = 0; a < 4; a++) if (a !== top) second = Math.max(second, probs[a]);
  if (probs[top] - second >= LEAD_MARGIN - EPS) return { leader: top, tied: [] };
  const tied = [];
  for (let a = 0; a < 4; a++) if (probs[top] - probs[a] < LEAD_MARGIN - EPS) tied.push(a);
  return { leader: -1, tied };
}
