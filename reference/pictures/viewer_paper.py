"""What the episode viewer quotes of the papers: TTA* Alg. 1-3 line by line, its Eq. 1-9, DAHLIA's sections.

A step of the viewer cites lines as ``("alg3", 4)``; the page shows the whole listing with those
lines marked, so a reader sees where in the pseudo-code the run is. The listings are the paper's
(tta-star.txt, Algorithms 1-3) with its arrows; the equations are given in plain text.
"""

from __future__ import annotations

ALGORITHMS = {
    "alg1": ("Algorithm 1 Task Tree Construct", (
        "function CONSTRUCT(plan_list)",
        "  root_node ← new Node(null)",
        "  for each plan in plan_list do",
        "    current_node ← root_node",
        "    for each subtask in plan do",
        "      match ← FindMatch(current_node, subtask)",
        "      if match is null then",
        "        new_child ← new Node(subtask)",
        "        AddChild(current_node, new_child)",
        "        current_node ← new_child",
        "      else",
        "        current_node ← match",
        "      end if",
        "    end for",
        "  end for",
        "  return root_node",
        "end function",
        "function FINDMATCH(parent_node, subtask)",
        "  child_node ← parent_node.first_child",
        "  while child_node is not null do",
        "    if child_node.subtask == subtask then",
        "      return child_node",
        "    end if",
        "    child_node ← child_node.next_sibling",
        "  end while",
        "  return null",
        "end function")),
    "alg2": ("Algorithm 2 Task Tree Expansion", (
        "function EXPAND(root_node)",
        "  failure_nodes ← []",
        "  FindFailures(root_node, failure_nodes)",
        "  for each target_node in failure_nodes do",
        "    alt_plan_list ← LLM.Generate(target_node)",
        "    current_node ← target_node",
        "    for each plan in alt_plan_list do",
        "      new_node ← ConstructBranch(plan)",
        "      InsertSibling(current_node, new_node)",
        "      current_node ← new_node",
        "    end for",
        "  end for",
        "  return root_node",
        "end function",
        "procedure FINDFAILURES(node, list)",
        "  if node is null then return",
        "  end if",
        "  if IsFailureProne(node.subtask) then",
        "    list.append(node)",
        "  end if",
        "  FindFailures(node.first_child, list)",
        "  FindFailures(node.next_sibling, list)",
        "end procedure")),
    "alg3": ("Algorithm 3 Recursive Execution with Backtracking", (
        "function EXECUTE(node)",
        "  if node is null then return FAILURE",
        "  end if",
        "  status ← AStarExecute(node)",
        "  if status is FAILURE then",
        "    fallback ← FindFallback(node)",
        "    return Execute(fallback)",
        "  end if",
        "  if node.is_leaf then return SUCCESS",
        "  end if",
        "  if Execute(node.first_child) is SUCCESS then",
        "    return SUCCESS",
        "  end if",
        "  fallback ← FindFallback(node.first_child)   (read as FindFallback(node), docs/spec-notes.md D2)",
        "  return Execute(fallback)",
        "end function")),
}

EQUATIONS = {
    "Eq. 1": "f(n) = g(n) + h(n)",
    "Eq. 2": "g(n) = α·C_path(H_n, G) + (1 − α)·C_state(s_n, G)",
    "Eq. 3": "C_path(H_n, G) = 1 − Σ_{τ_i ∈ D_rel} w_i · sim(E(H_n), E(H_τi))",
    "Eq. 4": "w_i = Softmax(sim(E(G), E(G_τi)) / T)",
    "Eq. 5": "C_state(s_n, G) = 1 − max sim(obs(s_n), obs(s_τ)), s_τ ∈ S",
    "Eq. 6": "h(n) = α·C_action(s_n, a, G) + (1 − α)·C_key(a, G)",
    "Eq. 7": "C_action = Norm((1/m) Σ_i |LLM(obs(s_n), a, G)|_i)",
    "Eq. 8": "Norm(x) = 1 − exp(−(x/8)³)",
    "Eq. 9": "C_key = 1 − (1/|D_prog|) Σ_{τ_i ∈ D_prog} index(a, τ_i) / |τ_i|",
}

# The TTA* sections a step may cite besides the listings and equations, and DAHLIA's.
SECTIONS = {
    "TTA* Sec. III-A": "planners of different styles propose subtask sequences; the tree merges them, "
                       "its leftmost branch (where most planners agree) is the default path",
    "TTA* Sec. III-B": "inside a subtask, the LLM proposes candidate actions, each scored by f = g + h; "
                       "the best is expanded until the subtask's termination condition holds or the "
                       "search budget is spent",
    "DAHLIA Sec. III-B": "the planner's prompt: the API's method explanations, the coordinate axes, the "
                         "general requirements, progressive examples with chain-of-thought, the task",
    "DAHLIA Sec. III-C": "the code plan runs open loop, as a whole, against the manipulation API",
    "DAHLIA Sec. III-D": "the reporter compares the observations before and after with the instruction; "
                         "on failure its structured feedback goes into the next episode's prompt",
}
