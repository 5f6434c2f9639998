#!/usr/bin/env python3
"""Strips the exporter's provenance from ONNX files in place (train_bc.py's `strip_provenance`:
node doc strings and metadata, the model's `pkg.torch` metadata). The weights, inputs and
outputs are untouched, so a model computes what it did. Needs only the `onnx` package.

    python python/strip_onnx.py models/*.onnx
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from train_bc import strip_provenance  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for path in sys.argv[1:]:
        strip_provenance(path)
        print(path)
