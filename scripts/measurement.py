"""What every measurement script of scripts/ records beside its times, and how it writes its JSON:
the machine (platform, CPUs), the load average before it began and the UTC date, read by
docs_tables.py's `measured_on`."""
import json
import os
import platform
import time


def machine(load_before):
    return {
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "load_average_before": load_before,
        "date_utc": time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime()),
    }


def write(path, doc):
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
