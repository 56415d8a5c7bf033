This is not XML at all: just a sentence, and a { brace.
