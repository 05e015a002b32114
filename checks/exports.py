"""``eval "$(python -m aeroshell.checks.exports)"``: the portable arithmetic's variables
(:mod:`aeroshell.checks.arithmetic`) as shell ``export`` lines, for the shell that starts
processes which import numpy before aeroshell could pin it (``dask worker``, ``dask
scheduler``: docs/studies.md, "One arithmetic"). Prints nothing where the pin does not apply
(``AEROSHELL_ARITHMETIC=host``, another architecture)."""

import sys

from aeroshell.checks import arithmetic

if __name__ == "__main__":
    sys.stdout.write(arithmetic.shell_exports())
