//! The BCD / SCA solver and the schemes.
