"""The OpenSees benchmarks' convergence table: one run for every regularisation x steps
per record sample, each row printed as it comes."""


def convergence_table(columns, regularisations, steps, dt_record, run):
    """Print the table (Markdown, after a blank line); the rows of the runs that finished.

    Parameters
    ----------
    columns : list of str
        The header's cells; the first three are the regularisation (printed ``.0e``), the
        steps per record sample and the analysis step ``dt_record / n`` (s).
    regularisations, steps : sequences
        The grid, regularisation outermost.
    dt_record : float
        The record's sample interval (s).
    run : callable
        ``run(reg, n) -> (row, cells)``: ``row`` is returned to the caller, ``cells`` are
        the line's remaining cells (strings).

    Returns
    -------
    list
        The ``row`` of every run that finished, in the table's order.

    Raises
    ------
    Exception
        Whatever ``run`` raises but ``RuntimeError``: a run raising that (OpenSees failed
        after every fallback) is a line saying so, its other cells empty.
    """
    print()
    print("| " + " | ".join(columns) + " |")
    print("|---" * len(columns) + "|")
    rows = []
    for reg in regularisations:
        for n in steps:
            head = f"| {reg:.0e} | {n} | {dt_record / n:.3g} |"
            try:
                row, cells = run(reg, n)
            except RuntimeError as exc:
                print(f"{head} failed: {exc} |" + " |" * (len(columns) - 4), flush=True)
                continue
            rows.append(row)
            print(f"{head} " + " | ".join(cells) + " |", flush=True)
    return rows
