"""The case study: the paper's pipeline end to end on bundled or user data.

Stages, in order (each reads the previous stages' files in the output folder):
:data:`STAGES`. Entry points: :func:`drillstring.casestudy.pipeline.run_casestudy`
and ``drillrsm casestudy``. The SYNTHETIC default data come from
:mod:`drillstring.casestudy.virtual_lab`.
"""

STAGES = ("design", "traces", "responses", "fit", "codegen", "simulate", "report")
