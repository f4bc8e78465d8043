"""The real robot side: serial link (pyserial), camera (OpenCV) and Handy Board firmware."""
