#!/usr/bin/env python3
"""Strips the exporter's provenance from ONNX files in place (train_bc's `strip_provenance`:
node doc strings and metadata, the model's `pkg.torch` metadata). The weights, inputs and
outputs are untouched, so a model computes what it did. Needs only the `onnx` package.

    python -m arbor.training.strip_onnx models/*.onnx
"""

import argparse

from arbor.training.train_bc import strip_provenance


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("models", nargs="+", metavar="FILE.onnx", help="stripped in place")
    for path in ap.parse_args(argv).models:
        strip_provenance(path)
        print(path)


if __name__ == "__main__":
    main()
