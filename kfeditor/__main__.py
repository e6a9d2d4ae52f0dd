import sys

from kfeditor.cli import main

sys.exit(main())
