"""Golden digests: the bytes of every suite scene x mode, checked by the tests."""
